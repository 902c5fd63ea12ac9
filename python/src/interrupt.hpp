#pragma once
// Ctrl-C during a long C++ run (biped.run). Python runs signal handlers only in
// the main thread and only while it executes Python, so a thread inside C++ never
// sees them: the run goes to a worker thread while the calling thread, GIL
// released, wakes every kSignalPoll to run the handlers (PyErr_CheckSignals). A
// KeyboardInterrupt (any exception a handler raises) sets the run's stop token
// (SimOptions::stop, WalkOptions::stop), waits for the run to end with
// StopRequested a step later, and is raised.
#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <future>
#include <system_error>

namespace biped::py_bind {

inline constexpr std::chrono::milliseconds kSignalPoll{50};

// f() on a worker thread, its result or exception passed on. `python`: f calls
// into Python (a Python controller), so the worker keeps one thread state for all
// its calls instead of creating one per call.
template <typename F>
auto run_interruptible(std::atomic<bool>& stop, bool python, F f) -> decltype(f()) {
  namespace py = pybind11;
  using R = decltype(f());
  std::future<R> done;
  {
    py::gil_scoped_release nogil;
    try {
      done = std::async(std::launch::async, [&]() -> R {
        if (!python) return f();
        py::gil_scoped_acquire keep;
        py::gil_scoped_release run;
        return f();
      });
    } catch (const std::system_error&) {
      return f();  // no thread to be had: run here (Ctrl-C then waits for the end)
    }
    if (done.wait_for(kSignalPoll) == std::future_status::ready) return done.get();
  }
  for (;;) {
    if (PyErr_CheckSignals() != 0) {
      stop = true;
      {
        py::gil_scoped_release nogil;
        done.wait();
      }
      try {
        done.get();  // StopRequested, or whatever ended the run first: the signal's exception wins
      } catch (...) {
      }
      throw py::error_already_set();
    }
    py::gil_scoped_release nogil;
    if (done.wait_for(kSignalPoll) == std::future_status::ready) return done.get();
  }
}

}  // namespace biped::py_bind
