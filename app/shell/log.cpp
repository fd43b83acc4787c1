#include "app/shell/log.h"

#include <ctime>
#include <iostream>

namespace furrow::app {

void Log::add(LogLevel level, std::string text) {
  const std::time_t now = std::time(nullptr);
  char buf[16];
  std::strftime(buf, sizeof buf, "%H:%M:%S", std::localtime(&now));
  // Errors also go to stderr so a crash report or a terminal keeps them.
  if (level == LogLevel::Error) std::cerr << "furrow: " << text << "\n";
  std::lock_guard lock(mutex_);
  if (level == LogLevel::Error) ++errors_;
  entries_.push_back({level, buf, std::move(text)});
  while (entries_.size() > capacity_) entries_.pop_front();
}

std::vector<LogEntry> Log::entries() const {
  std::lock_guard lock(mutex_);
  return {entries_.begin(), entries_.end()};
}

LogEntry Log::last() const {
  std::lock_guard lock(mutex_);
  return entries_.empty() ? LogEntry{} : entries_.back();
}

size_t Log::error_count() const {
  std::lock_guard lock(mutex_);
  return errors_;
}

void Log::clear() {
  std::lock_guard lock(mutex_);
  entries_.clear();
  errors_ = 0;
}

}  // namespace furrow::app
