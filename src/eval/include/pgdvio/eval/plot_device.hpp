#pragma once
// The PLplot device for a plot file, checked before PLplot sees it: PLplot exits the process on
// an unknown device, so an unknown extension or a missing driver becomes an InputError instead.
#include <filesystem>
#include <functional>
#include <string>

namespace pgdvio {

/// "pngcairo" for .png, "svg" for .svg (any case); throws InputError naming `file` for another
/// extension, or when the driver is not installed (plplot-driver-cairo).
std::string plplot_device(const std::filesystem::path& file);

/// Writes one PLplot page of `width` × `height` pixels to `file`, whole or not at all: the device
/// is checked, the page is drawn into a temporary file beside `file` (PLplot also exits on a file
/// it cannot open, so that path is proved writable first) and renamed into place. The page has a
/// white background and colour 1 black; `before_init` runs before plinit (more colours,
/// sub-pages), `draw` between plinit and plend. Throws InputError naming `file`.
void write_plot(const std::filesystem::path& file, int width, int height, const std::function<void()>& before_init,
                const std::function<void()>& draw);

}  // namespace pgdvio
