#pragma once
// A sweep's points that differ only in schedule.seed are replicas of one state: per state and
// mean, the mean over the seeds with an error from their scatter, and how that scatter compares
// with the errors the runs quote (replica_estimate). Empty when no state has two seeds.
#include <string>
#include <vector>

#include "report.hpp"

namespace shaker {

std::string replicas_csv(const std::vector<SweepRow>& rows);
std::string replicas_markdown(const std::vector<SweepRow>& rows);

}  // namespace shaker
