#include <iostream>

#include "commands.hpp"
#include "core/errors.hpp"

namespace pois::app {

int report_error(std::exception_ptr error) {
  try {
    std::rethrow_exception(error);
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    return exit_bad_input;
  } catch (const std::exception& e) {
    std::cerr << "pois: " << e.what() << "\n";
    return exit_failure;
  } catch (...) {
    std::cerr << "pois: unknown error\n";
    return exit_failure;
  }
}

}  // namespace pois::app
