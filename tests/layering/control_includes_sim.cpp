// Must not compile: a file of engine/control (which sits below engine/sim) including a header of engine/sim.
#include "engine/control/esp_law.hpp"
#include "engine/sim/simulate.hpp"
