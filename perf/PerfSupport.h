#pragma once
// Shared set-up for the benchmarks: the reference house (when the dataset is
// present), a large generated map, and peak-memory readings.
#include <filesystem>
#include <string>

#include "taws/map/OccupancyGrid.h"

namespace taws::perf {

// `.../robis/maps/simple_house.yaml`, or empty when the dataset is absent
// (TAWS_DATASET_DIR overrides the configured location).
std::filesystem::path house_map_path();
// The reference start of the paper's experiments.
inline constexpr double kHouseStart[2] = {6.61, 5.41};

// Peak resident set size of this process, in bytes (VmHWM).
std::size_t peak_rss_bytes();

}  // namespace taws::perf
