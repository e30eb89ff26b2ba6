// Placeholder until campaigns land (issue 4).
#include "campaign/campaign.hpp"
