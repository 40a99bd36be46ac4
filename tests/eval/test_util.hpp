#pragma once
// Small helpers shared by the evaluation tests: the temporary folder, file and command helpers of
// test_files.hpp, and the real-data fixtures' folder.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <string>

#include "test_files.hpp"

namespace pgdvio::test {

inline std::filesystem::path shared_data() { return PGDVIO_SHARED_DATA; }

}  // namespace pgdvio::test
