#pragma once
// The frame lists of the folder formats.
#include <memory>
#include <string>

#include "pgdvio/io/folder_source.hpp"

namespace pgdvio {

/// An association file: `t_color color_path t_depth depth_path` (CID-SIMS associations.txt, TUM
/// associate.txt) or `t color_path depth_path`. A row whose first image path names a depth folder
/// and whose second names a colour folder is read depth-first. The frame takes the colour stamp.
std::unique_ptr<FrameList> make_association_list(const std::string& path);

/// TUM rgb.txt + depth.txt (`t path` rows), paired like the benchmark's associate.py: each colour
/// image with the nearest unused depth image within max_dt, unless a neighbouring colour image
/// is nearer to that depth image. Colour images left without a partner are dropped and counted.
std::unique_ptr<FrameList> make_tum_pair_list(const std::string& rgb_path,
                                              const std::string& depth_path, Timestamp max_dt);

}  // namespace pgdvio
