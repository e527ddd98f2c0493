#pragma once
// Roadmap files: a versioned, checksummed binary format for caching, and
// GraphML (OMPL PlannerData style: `coords`, `weight`) and JSON exports.
#include <filesystem>

#include "taws/roadmap/Roadmap.h"

namespace taws {

inline constexpr std::uint32_t kRoadmapFileVersion = 1;

// Written atomically. Throws Error on I/O failure.
void save_roadmap(const Roadmap& roadmap, const std::filesystem::path& path);
// Refuses (Error naming the file and problem) a foreign, truncated, corrupt or
// inconsistent file, or one from another format version.
Roadmap load_roadmap(const std::filesystem::path& path);
// The same from bytes in memory (`name` appears in messages).
Roadmap parse_roadmap(const std::string& bytes, const std::string& name);

void write_graphml(const Roadmap& roadmap, const std::filesystem::path& path);
// {"start": i, "nodes": [[x, y], ...], "edges": [[i, j, w], ...]}
void write_roadmap_json(const Roadmap& roadmap, const std::filesystem::path& path);

}  // namespace taws
