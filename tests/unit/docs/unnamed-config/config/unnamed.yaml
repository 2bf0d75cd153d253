# not named in the README
