// Long runs from Python: no GIL while the library works, Ctrl-C into a checkpoint, then KeyboardInterrupt.
#include <csignal>
#include <exception>

#include "python/bindings.hpp"
#include "triaxial/stop_signal.hpp"

namespace flexmem::python {

void run_interruptible(const std::function<void()>& work, const std::string& resume_hint) {
  int signal = 0;
  std::exception_ptr failure;
  {
    triaxial::StopSignalGuard guard;  // clears an earlier signal; the runs' own guards nest inside it
    py::gil_scoped_release no_gil;
    try {
      work();
    } catch (...) {
      failure = std::current_exception();
    }
    signal = triaxial::StopSignalGuard::signal_number();
  }  // Python's handlers are back
  if (signal == SIGINT) {
    std::string message = "stopped by Ctrl-C, checkpoint written; " + resume_hint;
    if (failure) {
      try {
        std::rethrow_exception(failure);
      } catch (const std::exception& e) {
        message = std::string(e.what()) + "\n" + message;
      } catch (...) {
      }
    }
    PyErr_SetString(PyExc_KeyboardInterrupt, message.c_str());
    throw py::error_already_set();
  }
  if (signal != 0) {
    std::raise(signal);  // handled now as Python would have (SIGTERM: the process ends)
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
  if (failure) std::rethrow_exception(failure);
}

}  // namespace flexmem::python
