#pragma once
// The PLplot device for a plot file, checked before PLplot sees it: PLplot exits the process on
// an unknown device, so an unknown extension or a missing driver becomes an InputError instead.
#include <filesystem>
#include <string>

namespace pgdvio {

/// "pngcairo" for .png, "svg" for .svg (any case); throws InputError naming `file` for another
/// extension, or when the driver is not installed (plplot-driver-cairo).
std::string plplot_device(const std::filesystem::path& file);

}  // namespace pgdvio
