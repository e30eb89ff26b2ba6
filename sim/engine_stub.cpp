// Placeholder until the engine lands (issue 3).
#include "sim/engine.hpp"
