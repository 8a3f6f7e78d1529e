// Reader for the CGATS text files colord-data ships (CIE colour matching functions, illuminants).
#pragma once
#include <string>
#include <vector>

namespace sweep {

struct CgatsSpectra {
  double start_nm = 0, end_nm = 0;
  std::vector<std::vector<double>> sets;  // each set has one value per band
  // Linear interpolation of set `s` at wavelength `nm` (0 outside the range).
  double at(size_t s, double nm) const;
};

CgatsSpectra read_cgats(const std::string& path);

}  // namespace sweep
