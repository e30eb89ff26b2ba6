// The pair loop built with -mavx (see sim/pair_loop.hpp and sim/CMakeLists.txt).

#define JAMFLOW_PAIR_LOOP_NS pair_loop_avx
#include "sim/pair_loop.hpp"
