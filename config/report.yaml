# The sections of `jointsim report --out DIR`: each entry runs one simulation config and puts its
# table (one row per run) and figures into DIR/<document>.md. To add a study to the docs, add one
# entry. Keys: docs/config.md, "jointsim report".
#   document     the markdown file (without .md) the section goes into
#   title        the section's heading
#   config       the simulation config it runs, relative to this file
#   text         optional paragraph above the table
#   run_figures  true: a paper-style figure per run (position, error, inputs; like Figs 7–18)
#   overlays     figures with one signal of several runs: {name, title, signal, curves: [{run, label}]},
#                signal error | abs_error (log scale) | torque (sent) | command (before the limits),
#                run = "<scenario>-<controller>"

sections:
  - document: paper-reproduction
    title: "Tables I–IV at 1 kHz (Figs 7–18)"
    config: paper.yaml
    run_figures: true
  - document: paper-reproduction
    title: "The continuous-time limit (10 kHz)"
    config: paper-continuous.yaml
  - document: paper-reproduction
    title: "Duration: feedback RMSE over 3, 4 and 5 s"
    config: paper-duration.yaml

  - document: beyond-the-paper
    title: "Input saturation and time-scaling"
    config: saturation.yaml
    overlays:
      - name: saturation-T05-combined-error
        title: "Combined controller, T = 0.5 s: tracking error under torque limits"
        signal: error
        curves:
          - {run: sat-T05-none-combined, label: "no limit (needs 27.2 N·m)"}
          - {run: sat-T05-10-combined, label: "|u| ≤ 10 N·m, saturated"}
          - {run: sat-T05-5-combined, label: "|u| ≤ 5 N·m, saturated"}
          - {run: scaled-T05-10-combined, label: "|u| ≤ 10 N·m, time-scaled to 0.853 s"}
          - {run: scaled-T05-5-combined, label: "|u| ≤ 5 N·m, time-scaled to 1.254 s"}
      - name: saturation-T05-combined-torque
        title: "Combined controller, T = 0.5 s: torque sent"
        signal: torque
        curves:
          - {run: sat-T05-none-combined, label: "no limit"}
          - {run: sat-T05-10-combined, label: "|u| ≤ 10 N·m, saturated"}
          - {run: scaled-T05-10-combined, label: "|u| ≤ 10 N·m, time-scaled"}
      - name: saturation-T1-error
        title: "T = 1 s (needs 7.5 N·m), |u| ≤ 5 N·m: tracking error of the three controllers"
        signal: error
        curves:
          - {run: sat-T1-5-feedback, label: "feedback"}
          - {run: sat-T1-5-feedforward, label: "feedforward"}
          - {run: sat-T1-5-combined, label: "combined"}

  - document: beyond-the-paper
    title: "Discretisation and delay"
    config: delay.yaml
    overlays:
      - name: delay-T05-combined
        title: "Combined controller, I = 1.0, T = 0.5 s: |error| (log scale)"
        signal: abs_error
        curves:
          - {run: delay0-I10-T05-paper-combined, label: "delay 0, paper controller"}
          - {run: delay1-I10-T05-paper-combined, label: "delay 1, paper controller"}
          - {run: delay1-I10-T05-comp-combined, label: "delay 1, compensated"}
      - name: delay-T1-combined
        title: "Combined controller, I = 1.0, T = 1 s: |error| (log scale)"
        signal: abs_error
        curves:
          - {run: delay0-I10-T1-paper-combined, label: "delay 0, paper controller"}
          - {run: delay1-I10-T1-paper-combined, label: "delay 1, paper controller"}
          - {run: delay1-I10-T1-comp-combined, label: "delay 1, compensated"}

  - document: beyond-the-paper
    title: "The compensated configuration"
    config: compensated.yaml
    run_figures: true

  - document: beyond-the-paper
    title: "Adaptation and learning"
    config: adaptive.yaml
    text: "Plant I = 1.2, model I = 1.0, T = 0.5 s, 1 kHz, one tick of command delay; goal E_max ≤ 1e-3 rad. A learning run's metrics are its last repetition's."
    overlays:
      - name: adaptation-error
        title: "Plant I = 1.2 (model 1.0), T = 0.5 s, delay 1: |error| (log scale)"
        signal: abs_error
        curves:
          - {run: baseline-combined, label: "paper's combined controller"}
          - {run: lead-only-combined, label: "lead, nominal model frozen"}
          - {run: adaptive-combined, label: "adaptive feedforward"}
          - {run: learning-combined, label: "iterative learning, repetition 5"}
