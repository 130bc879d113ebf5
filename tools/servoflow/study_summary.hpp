#pragma once
// The outputs of a study (an experiment with sweep: or monte_carlo:): per statistics group (a
// case, or a case at one sweep point) and metric the distribution of the metric over the group's
// runs, as statistics.csv and as tables; summary.csv with one row per run and its study values;
// and the box and scatter figures. Only completed runs count; failed ones are counted apart.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "experiment_executors.hpp"
#include "plot.hpp"

namespace servoflow::experiment {

struct GroupStatistics {
  std::string group;
  std::size_t runs = 0, failed = 0;  // failed: did not complete, or the metric is not a number
  double n = 0, mean = 0, std = 0, min = 0, p5 = 0, p25 = 0, p50 = 0, p75 = 0, p95 = 0, max = 0, worst = 0;
};

// For each metric of x (in order), one entry per group (in plan order).
std::vector<std::vector<GroupStatistics>> study_statistics(const ExperimentSpec& x, const std::vector<RunState>& runs);

// summary.csv: run,status,case[,point][,sample],<study keys>,<metrics>.
void write_study_summary_csv(const std::filesystem::path& file, const ExperimentSpec& x, const std::vector<RunState>& runs);
// statistics.csv: group,metric,runs,failed,mean,std,min,p5,p25,p50,p75,p95,max,worst.
void write_statistics_csv(const std::filesystem::path& file, const ExperimentSpec& x,
                          const std::vector<std::vector<GroupStatistics>>& stats);
// One Markdown table per metric (rows: groups).
std::string statistics_tables(const ExperimentSpec& x, const std::vector<std::vector<GroupStatistics>>& stats);
// What the study varies, as Markdown bullets.
std::string describe_study(const ExperimentSpec& x);

// The figure of a box or scatter plot; throws std::runtime_error when it has nothing to draw.
plot::Figure study_figure(const PlotSpec& p, const ExperimentSpec& x, const std::vector<RunState>& runs,
                          const std::vector<std::vector<GroupStatistics>>& stats);

}  // namespace servoflow::experiment
