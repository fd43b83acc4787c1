// The session log shown in the Log panel: thread-safe, bounded, with the full text of errors.
#pragma once
#include <deque>
#include <mutex>
#include <string>
#include <vector>

namespace furrow::app {

enum class LogLevel { Info, Warning, Error };

struct LogEntry {
  LogLevel level = LogLevel::Info;
  std::string time;  // HH:MM:SS local
  std::string text;
};

class Log {
 public:
  explicit Log(size_t capacity = 2000) : capacity_(capacity) {}
  void add(LogLevel level, std::string text);
  void info(std::string text) { add(LogLevel::Info, std::move(text)); }
  void warn(std::string text) { add(LogLevel::Warning, std::move(text)); }
  void error(std::string text) { add(LogLevel::Error, std::move(text)); }
  std::vector<LogEntry> entries() const;
  // The newest entry, for the status bar.
  LogEntry last() const;
  size_t error_count() const;
  void clear();

 private:
  mutable std::mutex mutex_;
  std::deque<LogEntry> entries_;
  size_t capacity_;
  size_t errors_ = 0;
};

}  // namespace furrow::app
