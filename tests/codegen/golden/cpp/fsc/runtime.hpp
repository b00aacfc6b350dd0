// fsc/runtime.hpp: the header-only runtime of FSC Designer's C++ target (part of fsc, not
// generated from a design). Generated states, transitions and controllers extend the base
// classes below as `final` classes; dispatch is static (CRTP and a switch over the active leaf),
// so the compiler can inline conditions and actions into the controller's step.
//
// Also here: a small reader for the driver's INPUTS.jsonl (objects of numbers, booleans and
// nested objects; exactly what SPEC section 7 inputs hold) and the writer of trace lines.
#ifndef FSC_RUNTIME_HPP
#define FSC_RUNTIME_HPP

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace fsc {

// ---- tracing hooks: the default costs nothing (empty inline functions) ----------------------

struct NoTrace {
  static void checked(int /*transition*/, bool /*value*/) {}
};

struct ExplainTrace {
  std::vector<std::pair<int, bool>> checks;
  void checked(int transition, bool value) { checks.emplace_back(transition, value); }
};

// ---- base classes ---------------------------------------------------------------------------

// A state: Derived provides `static void actions(Robot&)` (its actions in order) and
// `template <class Trace> static int select(const Robot&, Trace&, int& leaf)` (its transitions in
// priority order; returns the index of the transition taken or -1).
template <class Robot, class Derived>
struct State {
  using robot_type = Robot;
};

// A transition: Derived provides `static bool condition(const Robot&)`, `index` and
// `target_leaf` (-1: targetless, the configuration stays as it is).
template <class Robot, class Derived>
struct Transition {
  using robot_type = Robot;

  template <class Trace>
  static bool check(const Robot& robot, Trace& trace) {
    const bool value = Derived::condition(robot);
    trace.checked(Derived::index, value);
    return value;
  }

  static void take(int& leaf) {
    if constexpr (Derived::target_leaf >= 0) {
      leaf = Derived::target_leaf;
    } else {
      (void)leaf;
    }
  }
};

// What the driver prints about a leaf: its id, the active chain and the actions run.
struct LeafInfo {
  const char* id;
  std::vector<const char*> active;
  std::vector<const char*> actions;
};

// The controller: Derived provides `initial_leaf`, `dispatch(int& leaf, Robot&, Trace&)`,
// `leaf_info(int)` and `transition_id(int)`.
template <class Robot, class Derived>
class Controller {
 public:
  using robot_type = Robot;

  explicit Controller(Robot& robot) : robot_(robot), leaf_(Derived::initial_leaf) {}

  // One planner step (SPEC section 2); returns the index of the transition taken, or -1.
  // (the leaf is copied to a local so the compiler can keep it in a register)
  template <class Trace>
  int step(Trace& trace) {
    int leaf = leaf_;
    const int taken = Derived::dispatch(leaf, robot_, trace);
    leaf_ = leaf;
    return taken;
  }

  int step() {
    NoTrace trace;
    return step(trace);
  }

  void reset() { leaf_ = Derived::initial_leaf; }
  int leaf() const { return leaf_; }
  Robot& robot() { return robot_; }

 private:
  Robot& robot_;
  int leaf_;
};

// ---- inputs: one JSON object per line --------------------------------------------------------

struct Value {
  enum Kind { Bool, Int, Float } kind = Int;
  bool b = false;
  std::int64_t i = 0;
  double f = 0.0;

  // Input values must have the field's type (as the engine's robot requires); a float field
  // also takes an integer.
  bool as_bool() const {
    if (kind != Bool) throw std::runtime_error("expected true or false");
    return b;
  }
  std::int64_t as_int() const {
    if (kind != Int) throw std::runtime_error("expected an integer");
    return i;
  }
  double as_double() const {
    if (kind == Bool) throw std::runtime_error("expected a number");
    return kind == Float ? f : static_cast<double>(i);
  }
};

class JsonLine {
 public:
  explicit JsonLine(std::string_view text) : s_(text) {}

  // Calls sink(dotted_name, value) for every number or boolean; nested objects give dotted names.
  template <class Sink>
  void parse(Sink&& sink) {
    skip();
    object(std::string(), sink);
    skip();
    if (p_ != s_.size()) fail("unexpected text after the object");
  }

 private:
  std::string_view s_;
  std::size_t p_ = 0;

  [[noreturn]] void fail(const char* what) const {
    throw std::runtime_error(std::string(what) + " at column " + std::to_string(p_ + 1));
  }
  void skip() {
    while (p_ < s_.size() && (s_[p_] == ' ' || s_[p_] == '\t' || s_[p_] == '\r')) ++p_;
  }
  bool eat(char c) {
    skip();
    if (p_ < s_.size() && s_[p_] == c) {
      ++p_;
      return true;
    }
    return false;
  }
  std::string key() {
    if (!eat('"')) fail("expected a name in quotes");
    std::string out;
    while (p_ < s_.size() && s_[p_] != '"') {
      if (s_[p_] == '\\') fail("escapes are not allowed in names");
      out += s_[p_++];
    }
    if (p_ >= s_.size()) fail("unterminated name");
    ++p_;
    return out;
  }
  bool word(const char* w) {
    const std::size_t n = std::strlen(w);
    if (s_.substr(p_, n) == w) {
      p_ += n;
      return true;
    }
    return false;
  }
  template <class Sink>
  void object(const std::string& prefix, Sink& sink) {
    if (!eat('{')) fail("expected '{'");
    if (eat('}')) return;
    do {
      const std::string name = prefix.empty() ? key() : prefix + "." + key();
      if (!eat(':')) fail("expected ':'");
      skip();
      if (p_ < s_.size() && s_[p_] == '{') {
        object(name, sink);
      } else if (word("true")) {
        Value v;
        v.kind = Value::Bool;
        v.b = true;
        sink(name, v);
      } else if (word("false")) {
        Value v;
        v.kind = Value::Bool;
        sink(name, v);
      } else {
        sink(name, number());
      }
    } while (eat(','));
    if (!eat('}')) fail("expected ',' or '}'");
  }
  Value number() {
    const std::size_t start = p_;
    bool is_float = false;
    while (p_ < s_.size() && std::strchr("+-0123456789.eE", s_[p_]) != nullptr) {
      if (std::strchr(".eE", s_[p_]) != nullptr) is_float = true;
      ++p_;
    }
    if (p_ == start) fail("expected a number, true, false or an object");
    const std::string text(s_.substr(start, p_ - start));
    char* end = nullptr;
    errno = 0;
    Value v;
    if (is_float) {
      v.kind = Value::Float;
      v.f = std::strtod(text.c_str(), &end);
    } else {
      v.kind = Value::Int;
      v.i = std::strtoll(text.c_str(), &end, 10);
    }
    if (errno != 0 || end == nullptr || *end != '\0') fail("malformed number");
    return v;
  }
};

// ---- trace lines (SPEC section 7) -------------------------------------------------------------

template <class C>
void write_trace_line(std::ostream& out, long step, int leaf, int taken,
                      const ExplainTrace* explain) {
  const LeafInfo& info = C::leaf_info(leaf);
  out << "{\"step\": " << step << ", \"state\": \"" << info.id << "\", \"active\": [";
  for (std::size_t k = 0; k < info.active.size(); ++k) {
    out << (k ? ", \"" : "\"") << info.active[k] << '"';
  }
  out << "], \"actions\": [";
  for (std::size_t k = 0; k < info.actions.size(); ++k) {
    out << (k ? ", \"" : "\"") << info.actions[k] << '"';
  }
  out << "], \"transition\": ";
  if (taken >= 0) {
    out << '"' << C::transition_id(taken) << '"';
  } else {
    out << "null";
  }
  if (explain != nullptr) {
    out << ", \"checked\": [";
    for (std::size_t k = 0; k < explain->checks.size(); ++k) {
      out << (k ? ", [\"" : "[\"") << C::transition_id(explain->checks[k].first) << "\", "
          << (explain->checks[k].second ? "true" : "false") << ']';
    }
    out << ']';
  }
  out << "}\n";
}

// Runs controller C over the inputs and prints one trace line per step. `set_field` stores a
// dotted input name into the robot (false: the robot has no such field).
template <class C, class Robot, class SetField>
int run_jsonl(std::istream& in, const char* in_name, std::ostream& out, long steps, bool explain,
              SetField set_field) {
  Robot robot{};
  C controller(robot);
  std::string line;
  long number = 0;
  bool more = true;
  for (long step = 0; steps < 0 || step < steps; ++step) {
    if (more) {
      more = false;
      while (std::getline(in, line)) {
        ++number;
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank line
        try {
          JsonLine(line).parse([&](const std::string& name, const Value& value) {
            bool known = false;
            try {
              known = set_field(robot, name, value);
            } catch (const std::runtime_error& e) {
              throw std::runtime_error("field '" + name + "': " + e.what());
            }
            if (!known) {
              throw std::runtime_error("the platform declares no robot field '" + name + "'");
            }
          });
        } catch (const std::exception& e) {
          std::cerr << in_name << ":" << number << ": error: " << e.what() << "\n";
          return 2;
        }
        more = true;
        break;
      }
      if (!more && steps < 0) break;  // without --steps: one step per input line
    }
    const int leaf = controller.leaf();
    if (explain) {
      ExplainTrace trace;
      const int taken = controller.step(trace);
      write_trace_line<C>(out, step, leaf, taken, &trace);
    } else {
      const int taken = controller.step();
      write_trace_line<C>(out, step, leaf, taken, nullptr);
    }
  }
  out.flush();
  return 0;
}

// The command line of a generated driver: [--inputs FILE] [--steps N] [--explain].
template <class C, class Robot, class SetField>
int jsonl_main(int argc, char** argv, SetField set_field) {
  const char* inputs = nullptr;
  long steps = -1;
  bool explain = false;
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    if (arg == "--inputs" && k + 1 < argc) {
      inputs = argv[++k];
    } else if (arg == "--steps" && k + 1 < argc) {
      steps = std::strtol(argv[++k], nullptr, 10);
    } else if (arg == "--explain") {
      explain = true;
    } else {
      std::cerr << "usage: " << argv[0] << " [--inputs INPUTS.jsonl] [--steps N] [--explain]\n";
      return 2;
    }
  }
  if (inputs == nullptr || std::string(inputs) == "-") {
    return run_jsonl<C, Robot>(std::cin, "<stdin>", std::cout, steps, explain, set_field);
  }
  std::ifstream file(inputs);
  if (!file) {
    std::cerr << inputs << ": error: cannot open the inputs\n";
    return 2;
  }
  return run_jsonl<C, Robot>(file, inputs, std::cout, steps, explain, set_field);
}

}  // namespace fsc

#endif  // FSC_RUNTIME_HPP
