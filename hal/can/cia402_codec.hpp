#pragma once
// The whole CANopen / CiA 402 codec of jointd in one include: frames, COB-IDs, NMT and
// heartbeat, SYNC, EMCY, expedited SDO (both sides) with abort texts, the PDO mappings (pdo_map.hpp),
// the power state machine and the bus-load arithmetic. No sockets: see can_socket.hpp for those.

#include "hal/can/bus_load.hpp"
#include "hal/can/cia402_objects.hpp"
#include "hal/can/cia402_state.hpp"
#include "hal/can/cob_id.hpp"
#include "hal/can/decode_status.hpp"
#include "hal/can/emcy.hpp"
#include "hal/can/frame.hpp"
#include "hal/can/nmt.hpp"
#include "hal/can/pdo_map.hpp"
#include "hal/can/sdo.hpp"
#include "hal/can/sdo_abort.hpp"
#include "hal/can/sync.hpp"
