// The one logger of the library (STYLE.md: no std::cout in lib/). Messages go to stderr by
// default so that stdout stays clean for machine-readable output (--json).
#pragma once
#include <functional>
#include <sstream>
#include <string>

namespace bd::log {

enum class Level { debug = 0, info = 1, warn = 2, error = 3, quiet = 4 };

/// Messages below this level are dropped. Default: info.
void set_level(Level level);
Level level();
/// Replace the sink (default: stderr with a level prefix for warn/error). For tests and files.
void set_sink(std::function<void(Level, const std::string&)> sink);
void reset_sink();
void write(Level level, const std::string& message);

/// Sets the level for its lifetime and restores the previous one (tests silence set-up logs).
class ScopedLevel {
 public:
  explicit ScopedLevel(Level lv = Level::warn) : old_(level()) { set_level(lv); }
  ~ScopedLevel() { set_level(old_); }
  ScopedLevel(const ScopedLevel&) = delete;
  ScopedLevel& operator=(const ScopedLevel&) = delete;

 private:
  Level old_;
};

template <class... Args>
std::string cat(const Args&... args) {
  std::ostringstream os;
  os.precision(6);
  (os << ... << args);
  return os.str();
}
template <class... Args>
void debug(const Args&... args) {
  if (level() <= Level::debug) write(Level::debug, cat(args...));
}
template <class... Args>
void info(const Args&... args) {
  if (level() <= Level::info) write(Level::info, cat(args...));
}
template <class... Args>
void warn(const Args&... args) {
  if (level() <= Level::warn) write(Level::warn, cat(args...));
}
template <class... Args>
void error(const Args&... args) {
  if (level() <= Level::error) write(Level::error, cat(args...));
}

}  // namespace bd::log
