// Indices of refraction for materials: dispersive dielectrics (Sellmeier, Cauchy, named glasses)
// and conductors' complex indices n + ik from tables under scenes/data/ior/.
#pragma once
#include <string>
#include <vector>

#include "renderer/params.h"
#include "renderer/spectrum.h"

namespace sweep {

// Sellmeier: n²(λ) = 1 + Σ Bᵢ λ² / (λ² − Cᵢ), λ in µm, Cᵢ in µm².
SpectrumPtr make_sellmeier(std::array<double, 3> B, std::array<double, 3> C);
// Cauchy: n(λ) = A + B / λ², λ in µm, B in µm².
SpectrumPtr make_cauchy(double A, double B);

struct DielectricIor {
  SpectrumPtr eta;          // η_inside / η_outside per wavelength
  bool dispersive = false;  // varies with λ: refraction then terminates the secondary wavelengths
};
// Reads a dielectric's index from the material's keys (exactly one of them, default ior 1.5):
//   "ior": 1.5 | "BK7" | "N-SF11" | "fused_silica"   (named glasses use their Sellmeier fits)
//   "sellmeier": {"B": [B1, B2, B3], "C": [C1, C2, C3]}
//   "cauchy": {"A": 1.5, "B": 0.0042}
DielectricIor parse_dielectric_ior(Params& p, double default_ior = 1.5);

struct ConductorIor {
  SpectrumPtr n, k;
};
// A "wavelength_nm n k" table (see scenes/data/ior/README in the file headers).
ConductorIor load_conductor_table(const std::string& path);
// Reads a conductor's index: "metal": "Au" | "Ag" | "Cu" | "Al" (bundled tables), "ior_file":
// path, or "n" and "k" given as spectra (default: Au).
ConductorIor parse_conductor_ior(Params& p);

}  // namespace sweep
