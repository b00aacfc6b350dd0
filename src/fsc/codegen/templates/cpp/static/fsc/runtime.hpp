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

// What a controller's dispatch returns: the active leaf from the next step on, and the index
// of the transition taken (-1: none).
struct StepResult {
  int leaf;
  int taken;
};

// What the driver prints about a leaf: its id, the active chain and the actions run (lists
// end with nullptr: plain constant data, no code to run or compile).
struct LeafInfo {
  const char* id;
  const char* const* active;
  const char* const* actions;
};

// The controller: Derived provides `initial_leaf`, `dispatch(int leaf, Robot&, Trace&)`,
// `leaf_info(int)` and `transition_id(int)`.
template <class Robot, class Derived>
class Controller {
 public:
  using robot_type = Robot;

  explicit Controller(Robot& robot) : robot_(robot), leaf_(Derived::initial_leaf) {}

  // One planner step (SPEC section 2); returns the index of the transition taken, or -1.
  // (dispatch takes the leaf by value and returns the next one with the transition, both in
  // registers whether or not the compiler inlines it; the leaf is stored only when a
  // transition was taken, as a hand-written switch does)
  template <class Trace>
  int step(Trace& trace) {
    const StepResult r = Derived::dispatch(leaf_, robot_, trace);
    if (r.taken >= 0) leaf_ = r.leaf;
    return r.taken;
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

// ---- robots of designs without a platform -------------------------------------------------------

// Without a platform a field has no value until an input gives it, and reading it before is an
// error, as in the engine and in generated Python (not a silent false or 0.0).
class UnsetField : public std::runtime_error {
 public:
  explicit UnsetField(const char* field)
      : std::runtime_error(std::string("robot field '") + field + "' has no value yet") {}
  // The same error, said of the transition whose condition read the field.
  UnsetField(const UnsetField& e, const char* transition)
      : std::runtime_error(std::string("transition ") + transition + ": " + e.what()) {}
};

// A field of such a robot: assigned by the driver, read through the conversion (so conditions
// read it as a plain bool or double), which throws UnsetField before the first assignment.
template <class T>
class Dynamic {
 public:
  explicit Dynamic(const char* name) : name_(name) {}
  Dynamic& operator=(T value) {
    value_ = value;
    set_ = true;
    return *this;
  }
  operator T() const {
    if (!set_) throw UnsetField(name_);
    return value_;
  }

 private:
  const char* name_;
  T value_{};
  bool set_ = false;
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

// Stores one input value into a robot; false: the robot has no field of that name.
using SetField = bool (*)(void* robot, std::string_view name, const Value& value);

class JsonLine {
 public:
  explicit JsonLine(std::string_view text) : s_(text) {}

  // Stores every number or boolean of the object into the robot; nested objects give dotted
  // names (`{"ball": {"distance": 1}}` sets `ball.distance`).
  void parse(SetField set, void* robot) {
    skip();
    object(std::string(), set, robot);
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
  static void store(SetField set, void* robot, const std::string& name, const Value& value) {
    bool known = false;
    try {
      known = set(robot, name, value);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error("field '" + name + "': " + e.what());
    }
    if (!known) throw std::runtime_error("the platform declares no robot field '" + name + "'");
  }
  void object(const std::string& prefix, SetField set, void* robot) {
    if (!eat('{')) fail("expected '{'");
    if (eat('}')) return;
    do {
      const std::string name = prefix.empty() ? key() : prefix + "." + key();
      if (!eat(':')) fail("expected ':'");
      skip();
      Value v;
      if (p_ < s_.size() && s_[p_] == '{') {
        object(name, set, robot);
        continue;
      } else if (word("true")) {
        v.kind = Value::Bool;
        v.b = true;
      } else if (word("false")) {
        v.kind = Value::Bool;
      } else {
        v = number();
      }
      store(set, robot, name, v);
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

// ---- the driver: inputs in, trace lines (SPEC section 7) out ------------------------------------

// One controller as the driver sees it. Type-erased so that reading, writing and the command
// line are compiled once per program, not once per controller (many designs can share one
// program; stepping itself stays statically dispatched).
struct Program {
  void* robot;
  void* controller;
  SetField set;
  int (*leaf)(void* controller);
  int (*step)(void* controller, ExplainTrace* explain);  // explain null: no tracing
  const LeafInfo& (*leaf_info)(int leaf);
  const char* (*transition_id)(int transition);
};

inline void write_trace_line(std::ostream& out, const Program& p, long step, int leaf, int taken,
                             const ExplainTrace* explain) {
  const LeafInfo& info = p.leaf_info(leaf);
  out << "{\"step\": " << step << ", \"state\": \"" << info.id << "\", \"active\": [";
  for (std::size_t k = 0; info.active[k] != nullptr; ++k) {
    out << (k ? ", \"" : "\"") << info.active[k] << '"';
  }
  out << "], \"actions\": [";
  for (std::size_t k = 0; info.actions[k] != nullptr; ++k) {
    out << (k ? ", \"" : "\"") << info.actions[k] << '"';
  }
  out << "], \"transition\": ";
  if (taken >= 0) {
    out << '"' << p.transition_id(taken) << '"';
  } else {
    out << "null";
  }
  if (explain != nullptr) {
    out << ", \"checked\": [";
    for (std::size_t k = 0; k < explain->checks.size(); ++k) {
      out << (k ? ", [\"" : "[\"") << p.transition_id(explain->checks[k].first) << "\", "
          << (explain->checks[k].second ? "true" : "false") << ']';
    }
    out << ']';
  }
  out << "}\n";
}

// Steps the controller once per input line (or `steps` times: later steps keep the last
// values) and prints one trace line per step. 0: done; 1: a step failed (a field without a
// value); 2: bad input.
inline int run_jsonl(Program& p, std::istream& in, const char* in_name, std::ostream& out,
                     long steps, bool explain) {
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
          JsonLine(line).parse(p.set, p.robot);
        } catch (const std::exception& e) {
          std::cerr << in_name << ":" << number << ": error: " << e.what() << "\n";
          return 2;
        }
        more = true;
        break;
      }
      if (!more && steps < 0) break;  // without --steps: one step per input line
    }
    const int leaf = p.leaf(p.controller);
    ExplainTrace trace;
    int taken = -1;
    try {
      taken = p.step(p.controller, explain ? &trace : nullptr);
    } catch (const UnsetField& e) {
      out.flush();
      std::cerr << "error: step " << step << ": state " << p.leaf_info(leaf).id << ": "
                << e.what() << "\n";
      return 1;
    }
    write_trace_line(out, p, step, leaf, taken, explain ? &trace : nullptr);
  }
  out.flush();
  return 0;
}

// The command line of a generated driver: [--inputs FILE] [--steps N] [--explain].
inline int program_main(int argc, char** argv, Program& p) {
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
    return run_jsonl(p, std::cin, "<stdin>", std::cout, steps, explain);
  }
  std::ifstream file(inputs);
  if (!file) {
    std::cerr << inputs << ": error: cannot open the inputs\n";
    return 2;
  }
  return run_jsonl(p, file, inputs, std::cout, steps, explain);
}

// main() of a generated driver: controller C over robot type Robot, inputs stored by Set.
template <class C, class Robot, bool (*Set)(Robot&, std::string_view, const Value&)>
int jsonl_main(int argc, char** argv) {
  Robot robot{};
  C controller(robot);
  Program p{&robot,
            &controller,
            [](void* r, std::string_view name, const Value& value) {
              return Set(*static_cast<Robot*>(r), name, value);
            },
            [](void* c) { return static_cast<C*>(c)->leaf(); },
            [](void* c, ExplainTrace* explain) {
              return explain != nullptr ? static_cast<C*>(c)->step(*explain)
                                        : static_cast<C*>(c)->step();
            },
            &C::leaf_info,
            &C::transition_id};
  return program_main(argc, argv, p);
}

}  // namespace fsc

#endif  // FSC_RUNTIME_HPP
