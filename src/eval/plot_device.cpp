#include "pgdvio/eval/plot_device.hpp"

#include <plplot.h>

#include <algorithm>
#include <cctype>
#include <vector>

#include "pgdvio/core/error.hpp"

namespace pgdvio {

namespace {

bool has_device(const std::string& name) {
  int n = 128;
  std::vector<const char*> menu(n), devs(n);
  const char** pm = menu.data();
  const char** pd = devs.data();
  plgDevs(&pm, &pd, &n);
  for (int i = 0; i < n; ++i) {
    if (devs[i] && name == devs[i]) return true;
  }
  return false;
}

}  // namespace

std::string plplot_device(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  std::string device;
  if (ext == ".png") device = "pngcairo";
  else if (ext == ".svg") device = "svg";
  else throw InputError(file.string(), 0, "plot file must end in .png or .svg");
  if (!has_device(device))
    throw InputError(file.string(), 0, "PLplot device '" + device + "' is not installed (plplot-driver-cairo)");
  return device;
}

}  // namespace pgdvio
