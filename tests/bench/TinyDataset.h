#pragma once
// A ROB-IS-shaped dataset small enough for unit tests: a two-room "house"
// (9 m x 7 m, a wall with a doorway), problems NN = 1, 2, 4 (the last with
// four orders of one doughnut each: three distractors), variants 0 and 1, and
// a preference file with a hard region over part of a doughnut's ring and a
// soft one. Laid out like data/robis, so `taws bench --dataset` reads it.
#include <filesystem>
#include <string>

namespace taws::test {

inline constexpr int kTinyVariants = 2;

// Writes the dataset into `dir` (maps/, object_config/, pddl_problems/, prefs/).
void write_tiny_dataset(const std::filesystem::path& dir);

// The report's tables (Table 1, Table 2, the optimality gap) of the sweep in
// `db` without their wall-clock rows, and with the database's file name as
// "DB": equal for any two sweeps of the same runs.
std::string timeless_tables(const std::filesystem::path& db);

}  // namespace taws::test
