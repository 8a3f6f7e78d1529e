// The --bokeh flag of the analytic commands (psf, mtf): make_bokeh_from_spec, with every parse
// failure turned into a one-line InputError (its std::stod/std::stoi calls throw
// std::invalid_argument for "clipped_bowl:x" before its own try block is reached).
#pragma once
#include <memory>
#include <string>

#include "camera/bokeh.h"

namespace sweep {

std::unique_ptr<Bokeh> bokeh_from_cli(const std::string& spec);

}  // namespace sweep
