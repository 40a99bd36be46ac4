#include "pgdvio/eval/plot_device.hpp"

#include <plplot.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <system_error>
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

void write_plot(const std::filesystem::path& file, int width, int height, const std::function<void()>& before_init,
                const std::function<void()>& draw) {
  const std::string device = plplot_device(file);
  std::filesystem::path tmp = file;
  tmp += ".tmp" + std::to_string(static_cast<long>(::getpid())) + file.extension().string();
  if (std::FILE* f = std::fopen(tmp.c_str(), "w")) {
    std::fclose(f);
  } else {
    throw InputError(file.string(), 0, "cannot create plot file");
  }
  plsdev(device.c_str());
  plsfnam(tmp.c_str());
  plspage(0, 0, width, height, 0, 0);
  plscolbg(255, 255, 255);
  plscol0(1, 0, 0, 0);
  before_init();
  plinit();
  draw();
  plend();
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InputError(file.string(), 0, "cannot write plot file");
  }
}

}  // namespace pgdvio
