#include "renderer/tools/cgats.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace sweep {

double CgatsSpectra::at(size_t s, double nm) const {
  const auto& v = sets.at(s);
  double step = (end_nm - start_nm) / double(v.size() - 1);
  double f = (nm - start_nm) / step;
  if (f < -1e-9 || f > double(v.size() - 1) + 1e-9) return 0;
  size_t i = std::min(size_t(std::max(0.0, f)), v.size() - 2);
  double t = f - double(i);
  return (1 - t) * v[i] + t * v[i + 1];
}

CgatsSpectra read_cgats(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  CgatsSpectra out;
  std::string line;
  bool in_data = false, done = false;
  while (!done && std::getline(in, line)) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "SPECTRAL_START_NM") ls >> out.start_nm;
    else if (key == "SPECTRAL_END_NM") ls >> out.end_nm;
    else if (key == "BEGIN_DATA") in_data = true;
    else if (key == "END_DATA") done = true;  // files may repeat the block; the first is enough
    else if (in_data && !key.empty()) {
      std::istringstream vs(line);
      std::vector<double> v;
      double d;
      while (vs >> d) v.push_back(d);
      out.sets.push_back(v);
    }
  }
  if (out.sets.empty() || out.end_nm <= out.start_nm) throw std::runtime_error(path + ": no spectral data");
  return out;
}

}  // namespace sweep
