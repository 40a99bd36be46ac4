// Writes a VCU-RVI-layout bag of a given length, to measure the bag source's peak memory:
//   pgdvio_write_synthetic_bag long.bag 3000 640 480
//   /usr/bin/time -v pgdvio_read_bag long.bag      (compare "Maximum resident set size")
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "synthetic_bag.hpp"

int main(int argc, char** argv) {
  if (argc < 3 || argc == 4 || argc > 6) {
    std::fprintf(stderr, "usage: %s OUT.bag FRAMES [WIDTH HEIGHT [none|lz4|bz2]]\n", argv[0]);
    return 2;
  }
  pgdvio::testing::SyntheticBagSpec spec;
  spec.frames = std::atoi(argv[2]);
  if (argc >= 5) {
    spec.width = std::atoi(argv[3]);
    spec.height = std::atoi(argv[4]);
  }
  if (argc == 6) spec.compression = argv[5];
  try {
    pgdvio::testing::write_synthetic_bag(argv[1], spec);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
