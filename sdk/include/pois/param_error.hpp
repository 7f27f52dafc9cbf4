// A component's refusal of one parameter's value that only building the component can
// find (a model file that does not load, a body name the model lacks). The host reports
// it at that parameter's key in the manifest rather than at the component's table.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

#include "pois/component.hpp"

namespace pois {

class POIS_INTERFACE ParamError : public std::invalid_argument {
 public:
  ParamError(std::string param, const std::string& message)
      : std::invalid_argument(message), param_(std::move(param)) {}
  const std::string& param() const noexcept { return param_; }

 private:
  std::string param_;
};

}  // namespace pois
