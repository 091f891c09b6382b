// imupos-listen's live view on stdout: one line per device (pose, state, drift age, bias, rate),
// redrawn in place (ANSI) on a terminal, plain lines every period otherwise.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "listen/store.hpp"

namespace imupos::listen {

class Table {
 public:
  // period_s: the plain-line period when stdout is not a terminal.
  explicit Table(double period_s);

  // Draws when a period has passed since the last time, or when final.
  void Maybe(Store* store, double elapsed_s, bool final);

 private:
  static std::string Header();
  static std::string Line(const std::string& id, const Device& d, double rate);

  bool tty_;
  double period_s_;
  double last_s_ = -1e9;
  int drawn_ = 0;
  std::map<std::string, std::uint64_t> last_count_;
};

}  // namespace imupos::listen
