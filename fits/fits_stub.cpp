// Placeholder until fits land (issue 5).
#include "fits/fits.hpp"
