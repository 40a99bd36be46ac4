#pragma once
// A bounds check of a ROS1 bag's record structure, run before librosbag touches the file.
// librosbag trusts the lengths and offsets it reads (record header lengths, index offsets into
// chunks) and reads out of bounds when they are damaged; this walks the same structures with
// every length checked, so a damaged bag becomes an InputError instead of a crash.
#include <string>

namespace pgdvio::rosbag_io {

/// Checks the bag header, the connection and chunk-info records of the index, each chunk's header
/// and its index-data records, and for uncompressed chunks every record inside the chunk: lengths
/// must stay inside their enclosing region, and each index offset must point at a message record.
/// Compressed chunks are checked up to their index (their inside is checked by decompression).
/// Unindexed bags are left to librosbag to report. Throws InputError(path, 0, "damaged bag: ...")
/// or, for a file not starting with "#ROSBAG V2.0", "cannot read the bag (...)".
void check_bag_structure(const std::string& path);

}  // namespace pgdvio::rosbag_io
