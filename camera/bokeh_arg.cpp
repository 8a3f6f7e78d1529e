#include "camera/bokeh_arg.h"

#include <stdexcept>

namespace sweep {

std::unique_ptr<Bokeh> bokeh_from_cli(const std::string& spec) {
  try {
    return make_bokeh_from_spec(spec);
  } catch (const InputError&) {
    throw;
  } catch (const std::logic_error&) {  // std::invalid_argument, std::out_of_range from stod/stoi
    throw InputError("--bokeh " + spec + ": cannot parse the parameter");
  }
}

}  // namespace sweep
