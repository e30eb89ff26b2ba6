#pragma once
// Figures grad_snap_mono_e0.99 / e0.999 / e0.9999: (a) the velocity profile u'(y') and (b) a
// snapshot, read from the run's result.h5 through sim::read_result.

#include <string>
#include <vector>

#include "campaign/campaign.hpp"
#include "fits/fits.hpp"
#include "reports/figure_table.hpp"

namespace jamflow::reports {

/// Builds the table from the first done run of the campaign table that has a result file;
/// missing profiles or snapshots are reported in `notes`. Units: σ0 = m = k = 1, so
/// u' = u and y' = y (the paper's scaled variables, caption of grad_snap_mono_e0.99).
FigureTable build_profile_figure(const campaign::WorkspaceReader& ws, const fits::Table& table,
                                 std::vector<std::string>& notes);

}  // namespace jamflow::reports
