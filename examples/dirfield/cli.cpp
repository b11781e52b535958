// The dirfield command-line program: argument parsing, reports, thread limit, input (see cli.h).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli.h"

#include <json.h>

#include <dirfield/internal/parallel.h>

#include <algorithm>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <type_traits>

#include <unistd.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

namespace cli {

namespace {

const std::vector<Option>& common_options() {
  static const std::vector<Option> options = {
      {"report", "FILE.json", "write stage timings and counts as JSON"},
      {"threads", "N", "use at most N threads (default: all cores)"},
      {"help", "", "show this help"},
  };
  return options;
}

const Option* find_option(const Command& command, const std::string& name) {
  for (const auto* list : {&command.options, &common_options()})
    for (const Option& option : *list)
      if (option.name == name) return &option;
  return nullptr;
}

}  // namespace

std::string usage(const Command& command) {
  std::ostringstream out;
  out << "usage: dirfield " << command.name;
  for (const auto& p : command.positionals) out << ' ' << p;
  out << " [options]\n\n" << command.summary << "\n\noptions:\n";
  for (const auto* list : {&command.options, &common_options()})
    for (const Option& option : *list) {
      std::string left = "--" + option.name + (option.value_name.empty() ? "" : " " + option.value_name);
      out << "  " << std::left << std::setw(28) << left << ' ' << option.help
          << (option.repeatable ? " (repeatable)" : "") << '\n';
    }
  return out.str();
}

Arguments parse(const Command& command, int argc, char** argv, int first) {
  Arguments args;
  args.command = &command;
  for (int i = first; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.rfind("--", 0) == 0 && word.size() > 2) {
      std::string name = word.substr(2), value;
      const std::size_t equals = name.find('=');
      const bool inline_value = equals != std::string::npos;
      if (inline_value) {
        value = name.substr(equals + 1);
        name = name.substr(0, equals);
      }
      const Option* option = find_option(command, name);
      if (!option) throw Usage_error("unknown option --" + name);
      if (option->value_name.empty()) {
        if (inline_value) throw Usage_error("--" + name + " takes no value");
      } else if (!inline_value) {
        if (i + 1 >= argc) throw Usage_error("--" + name + " needs a value (" + option->value_name + ")");
        value = argv[++i];
      }
      auto& slot = args.values[name];
      if (!slot.empty() && !option->repeatable) throw Usage_error("--" + name + " is given twice");
      slot.push_back(value);
    } else {
      args.positional.push_back(word);
    }
  }
  if (args.has("help")) return args;
  if (args.positional.size() < command.positionals.size())
    throw Usage_error("missing " + command.positionals[args.positional.size()]);
  if (args.positional.size() > command.positionals.size())
    throw Usage_error("unexpected argument '" + args.positional[command.positionals.size()] + "'");
  return args;
}

std::string Arguments::text(const std::string& name, const std::string& fallback) const {
  auto it = values.find(name);
  return it == values.end() ? fallback : it->second.back();
}

std::vector<std::string> Arguments::all(const std::string& name) const {
  auto it = values.find(name);
  return it == values.end() ? std::vector<std::string>{} : it->second;
}

namespace {

/// Parses all of `text` as a T (std::stol or std::stod) in [min, max]; throws Usage_error naming `what`.
template <class T>
T parse_number(const std::string& what, const std::string& text, T min, T max) {
  std::size_t used = 0;
  T value{};
  try {
    if constexpr (std::is_integral_v<T>) value = std::stol(text, &used);
    else value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(double(value)))
    throw Usage_error(what + ": expected " + (std::is_integral_v<T> ? "an integer" : "a finite number") +
                      ", got '" + text + "'");
  if (value < min || value > max) {
    std::ostringstream message;
    message << what << ": " << text << " is out of range [" << min << ", " << max << "]";
    throw Usage_error(message.str());
  }
  return value;
}

}  // namespace

long parse_integer(const std::string& what, const std::string& text, long min, long max) {
  return parse_number(what, text, min, max);
}

double parse_real(const std::string& what, const std::string& text, double min, double max) {
  return parse_number(what, text, min, max);
}

long Arguments::integer(const std::string& name, long fallback, long min, long max) const {
  return has(name) ? parse_integer("--" + name, text(name), min, max) : fallback;
}

double Arguments::real(const std::string& name, double fallback, double min, double max) const {
  return has(name) ? parse_real("--" + name, text(name), min, max) : fallback;
}

namespace {

volatile std::sig_atomic_t interrupt_requested = 0;

extern "C" void on_interrupt(int) { interrupt_requested = 1; }

bool status_line() {
  static const bool terminal = isatty(STDERR_FILENO) == 1;
  return terminal;
}

/// What starts a new status line: back to its start and clear it (nothing when stderr is not a terminal).
const char* clear_status() { return status_line() ? "\r\033[K" : ""; }

}  // namespace

void catch_interrupts() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART | SA_RESETHAND;  // reads go on; the second signal takes the default action
  for (const int signal : {SIGINT, SIGTERM}) {
    struct sigaction before {};
    sigaction(signal, nullptr, &before);
    if (before.sa_handler != SIG_IGN) sigaction(signal, &action, nullptr);  // a shell's background job ignores SIGINT
  }
}

bool interrupted() { return interrupt_requested != 0; }

void warn(const std::string& message) {
  std::cerr << clear_status() << "dirfield: warning: " << message << std::endl;
}

Report::~Report() {
  if (!current_.empty()) std::cerr << clear_status() << std::flush;
}

void Report::stage(const std::string& name) {
  end_stage();
  if (interrupted()) throw Interrupted();
  current_ = name;
  start_ = std::chrono::steady_clock::now();
  if (status_line()) std::cerr << clear_status() << name << " ..." << std::flush;
}

void Report::end_stage() {
  if (current_.empty()) return;
  // A stage met again (each surface of a map has its own "normals") adds to its first entry.
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const auto same = std::find_if(stages_.begin(), stages_.end(), [&](const auto& s) { return s.first == current_; });
  if (same != stages_.end()) same->second += seconds;
  else stages_.emplace_back(current_, seconds);
  current_.clear();
  shown_percent_ = -1;
  std::cerr << clear_status() << std::flush;
}

std::function<bool(double)> Report::progress() {
  return [this](double fraction) {
    const int percent = int(std::clamp(fraction, 0., 1.) * 100);
    if (status_line() && percent != shown_percent_) {
      constexpr int width = 30;
      const int filled = percent * width / 100;
      std::cerr << clear_status() << current_ << " [" << std::string(std::size_t(filled), '#')
                << std::string(std::size_t(width - filled), '.') << "] " << std::setw(3) << percent << '%' << std::flush;
      shown_percent_ = percent;
    }
    return !interrupted();
  };
}

void Report::write(const std::string& filename) {
  end_stage();
  dirfield_programs::Json stages(10), report(10);
  for (const auto& [name, seconds] : stages_) stages.field(name, seconds);
  report.raw("stages_seconds", stages.str());
  for (const auto& [name, value] : numbers_) report.field(name, value);
  for (const auto& [name, value] : texts_) report.field(name, value);
  dirfield::internal::Atomic_file file(filename, std::ios::out);
  file.stream() << report.str(true) << '\n';
  file.commit();
}

void finish(Report& report, const Arguments& args, const Thread_limit& threads, std::size_t points) {
  report.count("points", double(points));
  report.count("threads", threads.threads());
  if (args.has("report")) report.write(args.text("report"));
}

Thread_limit::Thread_limit(long threads) : threads_(int(threads)) {
#ifdef CGAL_LINKED_WITH_TBB
  if (threads > 0)
    control_ = std::make_shared<tbb::global_control>(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  threads_ = int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
#else
  threads_ = 1;  // built without TBB: everything runs on one thread
#endif
}

Thread_limit::~Thread_limit() = default;

Point_cloud read_point_cloud(const std::string& filename) {
  // The checked reader's own array, converted once (read_points would copy it through an output iterator).
  dirfield::IO::internal::Point_file_header header;
  const auto read = dirfield::IO::internal::read_checked(filename, header);
  Point_cloud cloud;
  cloud.filename = filename;
  cloud.has_normals = header.has_normals;
  const std::size_t n = read.size();
  cloud.points.resize(n);
  cloud.normals.resize(n);
  cloud.indices.resize(n);
  // In parallel: the first touch of the arrays' pages is a large part of the cost.
  dirfield::internal::for_each_block<CGAL::Parallel_if_available_tag>(n, 1 << 16, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i != end; ++i) {
      const auto& [p, v] = read[i];
      cloud.points[i] = Point(p.x(), p.y(), p.z());
      cloud.normals[i] = header.has_normals ? Vector(v.x(), v.y(), v.z()) : Vector(0, 0, 0);
      cloud.indices[i] = i;
    }
  });
  return cloud;
}

}  // namespace cli
