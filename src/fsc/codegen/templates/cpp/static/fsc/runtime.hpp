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
#include <charconv>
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
#include <type_traits>
#include <utility>
#include <vector>

// The live link (SPEC section 9) in the driver: compiled in with FSC_LINK=1 (the generated
// Makefile's default; `make FSC_LINK=0` leaves it out); the step knows nothing of it.
#ifndef FSC_LINK
#define FSC_LINK 0
#endif
#if FSC_LINK
#include "fsc/link.hpp"
#endif

// The step's own functions (conditions, a state's actions, the dispatch) are inlined into
// the step whatever the compiler's size heuristics say, as a hand-written switch has them
// inline; a design of a thousand states would otherwise pay a call per condition.
// A condition returns `FSC_RARELY_BEGIN(value) FSC_RARELY_END`: told to be rarely true (a state
// lasts many steps), the compiler lays the step out as it does a hand-written switch, the
// checks of a state one after another and a transition taken out of their way (1,000 states:
// fewer instruction-cache misses a step than the hand-written switch; without it a quarter
// more). Two plain macros, not one taking the value, so the value's #line lines stay outside
// any macro's arguments.
#if defined(__GNUC__) || defined(__clang__)
#define FSC_INLINE inline __attribute__((always_inline))
#define FSC_RARELY_BEGIN __builtin_expect(static_cast<bool>
#define FSC_RARELY_END , 0)
#else
#define FSC_INLINE inline
#define FSC_RARELY_BEGIN static_cast<bool>
#define FSC_RARELY_END
#endif

namespace fsc {

// ---- JSON values of a record ("args", and "inputs" of SPEC section 9) ---------------------------

// A double as JSON, the shortest text that reads back the same; a whole number keeps ".0"
// (as Python writes a float), so every back end's lines look alike.
inline void append_number(std::string& out, double value) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, end.ptr);
  if (std::find_if(buffer, end.ptr, [](char c) { return c == '.' || c == 'e' || c == 'n'; }) ==
      end.ptr) {
    out += ".0";
  }
}

// One member `"name": value` of an "args" or "inputs" object; `separator` is "" for the first.
template <class T>
void append_field(std::string& out, const char*& separator, const char* name, const T& value) {
  out += separator;
  separator = ", ";
  out += '"';
  out += name;
  out += "\": ";
  if constexpr (std::is_same_v<T, bool>) {
    out += value ? "true" : "false";
  } else if constexpr (std::is_integral_v<T>) {
    out += std::to_string(value);
  } else {
    append_number(out, static_cast<double>(value));
  }
}

// ---- tracing hooks: the default costs nothing (empty inline functions) ----------------------

// A trace hook is called only when it is on (if constexpr): without one, nothing of it is
// compiled into the step. `enabled`: the conditions checked; `records_args`: the arguments
// each action is given (SPEC section 8.2).
struct NoTrace {
  static constexpr bool enabled = false;
  static constexpr bool records_args = false;
  static void checked(int /*transition*/, bool /*value*/) {}
  template <class T>
  static void arg(int /*action*/, const char* /*name*/, const T& /*value*/) {}
};

// The arguments of the actions of one step, as the JSON of the trace's "args".
struct ArgsTrace {
  static constexpr bool enabled = false;
  static constexpr bool records_args = true;
  std::vector<std::string> args;  // per action of the step: "" (none) or `"x": 1.5, ...`
  static void checked(int /*transition*/, bool /*value*/) {}
  template <class T>
  void arg(int action, const char* name, const T& value) {
    if (args.size() <= static_cast<std::size_t>(action)) args.resize(action + 1);
    std::string& out = args[action];
    const char* separator = out.empty() ? "" : ", ";
    append_field(out, separator, name, value);
  }
};

struct ExplainTrace : ArgsTrace {
  static constexpr bool enabled = true;
  std::vector<std::pair<int, bool>> checks;
  void checked(int transition, bool value) { checks.emplace_back(transition, value); }
};

[[noreturn]] [[gnu::cold]] inline void backwards(double now, double last) {
  throw std::runtime_error("the time " + std::to_string(now) + " is before the last step's " +
                           std::to_string(last) + " (a step's time never goes backwards)");
}

// The clock of a design that reads state.time or state.steps (SPEC section 8.1): the number
// and time of the step, and per depth of the active chain the entry step and time of the
// state there; `enter_from`: the depth from which the chain is still to be entered.
template <int Depth>
struct Clock {
  std::int64_t step = -1;
  double now = -HUGE_VAL;
  std::int64_t entry_step[Depth] = {};
  double entry_time[Depth] = {};
  int enter_from = 0;

  // A new step: its time is the host's (never earlier than the last), else step * period.
  FSC_INLINE void tick(double host_now, bool given, double period) {
    ++step;
    if (given) {
      if (!(host_now >= now)) backwards(host_now, now);
      now = host_now;
    } else {
      now = static_cast<double>(step) * period;
    }
  }
  // The states of the chain from enter_from on are entered in this step.
  FSC_INLINE void enter() {
    for (int d = enter_from; d < Depth; ++d) {
      entry_step[d] = step;
      entry_time[d] = now;
    }
    enter_from = Depth;
  }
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

  template <class Trace, class... Clock>
  FSC_INLINE static bool check(const Robot& robot, Trace& trace, const Clock&... clock) {
    const bool value = Derived::condition(robot, clock...);
    if constexpr (Trace::enabled) trace.checked(Derived::index, value);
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

// What the driver prints about a leaf: its id, the active chain and the actions run (lists
// end with nullptr: plain constant data, no code to run or compile).
struct LeafInfo {
  const char* id;
  const char* const* active;
  const char* const* actions;
  bool has_args;  // an action there has parameters: the trace line has "args"
};

// The controller: Derived provides `initial_leaf`, `dispatch(Trace&, double now, bool given)`
// (one step: runs the active leaf's actions, tries its transitions, stores the next leaf in
// `leaf_` itself and returns the index of the transition taken or -1), `decide_act`,
// `leaf_info(int)` and `transition_id(int)`.
template <class Robot, class Derived>
class Controller {
 public:
  using robot_type = Robot;

  // The controller holds its robot (the sensors write it, the actions act on it): the step
  // reads its fields where they are, as a hand-written switch over a robot of its own does,
  // with no pointer to follow first.
  Controller() = default;
  explicit Controller(const Robot& robot) : robot_(robot) {}

  // One planner step (SPEC section 2); returns the index of the transition taken, or -1.
  // (the switch of dispatch stores the next leaf where a transition is taken, as a
  // hand-written switch does: nothing is packed, returned and tested in between)
  template <class Trace>
  int step(Trace& trace) {
    return static_cast<Derived&>(*this).dispatch(trace, 0.0, false);
  }

  int step() {
    NoTrace trace;
    return step(trace);
  }

  // A step at the host's time `now` (seconds; SPEC section 8.1): a design that reads
  // state.time measures it from there instead of step * period.
  template <class Trace>
  int step_at(Trace& trace, double now) {
    return static_cast<Derived&>(*this).dispatch(trace, now, true);
  }

  int step_at(double now) {
    NoTrace trace;
    return step_at(trace, now);
  }

  void reset() { leaf_ = Derived::initial_leaf; }
  int leaf() const { return leaf_; }
  Robot& robot() { return robot_; }

 protected:
  // the leaf first: at offset 0 of the controller, each store of the next leaf (one per
  // transition in the switch) is encoded without a displacement, as a hand-written
  // controller's `state` member is (1,000 states: ~5,000 bytes less code in the step)
  int leaf_ = Derived::initial_leaf;
  Robot robot_{};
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
  bool has_value() const { return set_; }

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
  // "@time" (SPEC section 8.1) is not a field: its number goes to `time` and `given`.
  void parse(SetField set, void* robot, double* time = nullptr, bool* given = nullptr) {
    time_ = time;
    given_ = given;
    skip();
    object(std::string(), set, robot);
    skip();
    if (p_ != s_.size()) fail("unexpected text after the object");
  }

 private:
  std::string_view s_;
  std::size_t p_ = 0;
  double* time_ = nullptr;
  bool* given_ = nullptr;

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
      if (prefix.empty() && name == "@time") {
        if (v.kind == Value::Bool || time_ == nullptr) fail("'@time' must be a number of seconds");
        *time_ = v.as_double();
        if (!std::isfinite(*time_)) fail("'@time' must be a finite number of seconds");
        *given_ = true;
        continue;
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
  bool decide_act;  // the line describes the leaf active after the step (SPEC 8.4)
  // one step; the trace notes the arguments, and with explain the conditions; `given`: the
  // inputs line gave the step's time `now`
  int (*step)(void* controller, ExplainTrace& trace, bool explain, double now, bool given);
  const LeafInfo& (*leaf_info)(int leaf);
  const char* (*transition_id)(int transition);
  const char* hello = nullptr;  // the live link's hello object (SPEC section 9)
  double period = 0.01;         // seconds per step: "@time" when the inputs give none
  // the robot's field values as `"name": value, ...` ("inputs"); nullptr: not generated
  void (*fields)(const void* robot, std::string& out) = nullptr;
};

// How the driver runs: what each line holds and where it goes besides stdout.
struct RunOptions {
  long steps = -1;  // -1: one step per input line
  bool explain = false;
  bool record_inputs = false;  // each line says the robot's field values ("inputs")
  bool flush = false;          // each line written at once (a simulator in lockstep reads it)
#if FSC_LINK
  LinkPublisher* link = nullptr;
#endif
};


// A trace line up to its closing brace (the caller appends "inputs", "@time" and "}").
inline void trace_line(std::string& out, const Program& p, long step, int leaf, int taken,
                       const ExplainTrace* explain, bool checked) {
  const LeafInfo& info = p.leaf_info(leaf);
  out += "{\"step\": ";
  out += std::to_string(step);
  out += ", \"state\": \"";
  out += info.id;
  out += "\", \"active\": [";
  for (std::size_t k = 0; info.active[k] != nullptr; ++k) {
    out += k ? ", \"" : "\"";
    out += info.active[k];
    out += '"';
  }
  out += "], \"actions\": [";
  for (std::size_t k = 0; info.actions[k] != nullptr; ++k) {
    out += k ? ", \"" : "\"";
    out += info.actions[k];
    out += '"';
  }
  out += "]";
  if (info.has_args) {
    out += ", \"args\": [";
    for (std::size_t k = 0; info.actions[k] != nullptr; ++k) {
      out += k ? ", {" : "{";
      if (explain != nullptr && k < explain->args.size()) out += explain->args[k];
      out += '}';
    }
    out += ']';
  }
  out += ", \"transition\": ";
  if (taken >= 0) {
    out += '"';
    out += p.transition_id(taken);
    out += '"';
  } else {
    out += "null";
  }
  if (explain != nullptr && checked) {
    out += ", \"checked\": [";
    for (std::size_t k = 0; k < explain->checks.size(); ++k) {
      out += k ? ", [\"" : "[\"";
      out += p.transition_id(explain->checks[k].first);
      out += explain->checks[k].second ? "\", true]" : "\", false]";
    }
    out += ']';
  }
}

inline void write_trace_line(std::ostream& out, const Program& p, long step, int leaf, int taken,
                             const ExplainTrace* explain, bool checked) {
  std::string line;
  trace_line(line, p, step, leaf, taken, explain, checked);
  line += "}\n";
  out << line;
}

// Steps the controller once per input line (or `steps` times: later steps keep the last
// values) and prints one trace line per step. 0: done; 1: a step failed (a field without a
// value); 2: bad input.
inline int run_jsonl(Program& p, std::istream& in, const char* in_name, std::ostream& out,
                     const RunOptions& options) {
  const long steps = options.steps;
  const bool explain = options.explain;
  std::string line;
  std::string text;
  std::string inputs;
  long number = 0;
  bool more = true;
  double last_time = -HUGE_VAL;
  for (long step = 0; steps < 0 || step < steps; ++step) {
    double now = 0.0;
    bool given = false;
    if (more) {
      more = false;
      while (std::getline(in, line)) {
        ++number;
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank line
        try {
          JsonLine(line).parse(p.set, p.robot, &now, &given);
          if (given && now < last_time) {
            throw std::runtime_error("'@time' goes backwards: " + std::to_string(now) +
                                     " after " + std::to_string(last_time));
          }
        } catch (const std::exception& e) {
          std::cerr << in_name << ":" << number << ": error: " << e.what() << "\n";
          return 2;
        }
        if (given) last_time = now;
        more = true;
        break;
      }
      if (!more && steps < 0) break;  // without --steps: one step per input line
    }
    if (options.record_inputs) {  // as the step's conditions see them
      inputs.clear();
      p.fields(p.robot, inputs);
    }
    const int before = p.leaf(p.controller);
    ExplainTrace trace;
    int taken = -1;
    try {
      taken = p.step(p.controller, trace, explain, now, given);
    } catch (const std::runtime_error& e) {
      out.flush();
      std::cerr << "error: step " << step << ": state " << p.leaf_info(before).id << ": "
                << e.what() << "\n";
      return 1;
    }
    const int ran = p.decide_act ? p.leaf(p.controller) : before;
    text.clear();
    trace_line(text, p, step, ran, taken, &trace, explain);
    const std::size_t body = text.size();
    if (options.record_inputs) {
      text += ", \"inputs\": {";
      text += inputs;
      text += '}';
    }
    text += "}\n";
#if FSC_LINK
    if (options.link != nullptr) {
      if (options.link->watched()) {  // "@time", then "inputs" last (SPEC section 9)
        std::string published(text, 0, body);
        published += ", \"@time\": ";
        append_number(published, given ? now : static_cast<double>(step) * p.period);
        published.append(text, body, text.size() - body - 2);
        published += '}';
        options.link->publish(std::move(published));
      } else {
        options.link->skip();
      }
    }
#else
    (void)body;
#endif
    out << text;  // after publishing: whoever reads it may count on the viewers having it
    if (options.flush) out.flush();
  }
  out.flush();
  return 0;
}

// The command line of a generated driver: [--inputs FILE] [--steps N] [--explain]
// [--record-inputs] [--flush] [--link PORT [--link-host HOST] [--link-wait N]].
inline int program_main(int argc, char** argv, Program& p) {
  const char* inputs = nullptr;
  RunOptions options;
  long link_port = -1;
  const char* link_host = "127.0.0.1";
  long link_wait = 0;
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    if (arg == "--inputs" && k + 1 < argc) {
      inputs = argv[++k];
    } else if (arg == "--steps" && k + 1 < argc) {
      options.steps = std::strtol(argv[++k], nullptr, 10);
    } else if (arg == "--explain") {
      options.explain = true;
    } else if (arg == "--record-inputs" && p.fields != nullptr) {
      options.record_inputs = true;
    } else if (arg == "--flush") {
      options.flush = true;
    } else if (arg == "--link" && k + 1 < argc) {
      link_port = std::strtol(argv[++k], nullptr, 10);
    } else if (arg == "--link-host" && k + 1 < argc) {
      link_host = argv[++k];
    } else if (arg == "--link-wait" && k + 1 < argc) {
      link_wait = std::strtol(argv[++k], nullptr, 10);
    } else {
      std::cerr << "usage: " << argv[0] << " [--inputs INPUTS.jsonl] [--steps N] [--explain]"
                << (p.fields != nullptr ? " [--record-inputs]" : "") << " [--flush]"
                << (FSC_LINK ? " [--link PORT [--link-host HOST] [--link-wait N]]" : "")
                << "\n";
      return 2;
    }
  }
#if FSC_LINK
  std::unique_ptr<LinkPublisher> link;
  if (link_port >= 0) {
    try {
      link = std::make_unique<LinkPublisher>(static_cast<int>(link_port), p.hello, link_host);
    } catch (const std::exception& e) {
      std::cerr << "error: --link: " << e.what() << "\n";
      return 2;
    }
    std::cerr << "publishing on " << link_host << ":" << link->port() << std::endl;
    if (link_wait > 0) link->wait_for_viewers(static_cast<int>(link_wait));
    options.link = link.get();
    options.explain = true;  // the link's records say 'checked'
  }
#else
  if (link_port >= 0) {
    std::cerr << "error: --link: this program was built without the live link: compile it with "
                 "-DFSC_LINK=1 -pthread (a Makefile fsc generated does so unless FSC_LINK=0)\n";
    return 2;
  }
  (void)link_host;
  (void)link_wait;
#endif
  if (inputs == nullptr || std::string(inputs) == "-") {
    return run_jsonl(p, std::cin, "<stdin>", std::cout, options);
  }
  std::ifstream file(inputs);
  if (!file) {
    std::cerr << inputs << ": error: cannot open the inputs\n";
    return 2;
  }
  return run_jsonl(p, file, inputs, std::cout, options);
}

// main() of a generated driver: controller C over robot type Robot, inputs stored by Set,
// the robot's values written by Fields (for --record-inputs).
template <class C, class Robot, bool (*Set)(Robot&, std::string_view, const Value&),
          void (*Fields)(std::string&, const Robot&) = nullptr>
int jsonl_main(int argc, char** argv) {
  C controller;
  Program p{&controller.robot(),
            &controller,
            [](void* r, std::string_view name, const Value& value) {
              return Set(*static_cast<Robot*>(r), name, value);
            },
            [](void* c) { return static_cast<C*>(c)->leaf(); },
            C::decide_act,
            [](void* c, ExplainTrace& trace, bool explain, double now, bool given) {
              C& controller = *static_cast<C*>(c);
              if (explain) {
                return given ? controller.step_at(trace, now) : controller.step(trace);
              }
              ArgsTrace& args = trace;  // arguments only: the conditions stay unrecorded
              return given ? controller.step_at(args, now) : controller.step(args);
            },
            &C::leaf_info,
            &C::transition_id,
            C::link_hello,
            C::link_period};
  if constexpr (Fields != nullptr) {
    p.fields = [](const void* r, std::string& out) { Fields(out, *static_cast<const Robot*>(r)); };
  }
  return program_main(argc, argv, p);
}

}  // namespace fsc

#endif  // FSC_RUNTIME_HPP
