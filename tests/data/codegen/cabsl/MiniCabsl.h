// A minimal stand-in for CABSL's macro header (Cabsl.h), written for the tests: just enough
// that g++ -fsyntax-only checks a generated option's structure and C++ the way B-Human's
// framework compiles it. An option is a member function of the behaviour class: called with
// a struct of its arguments (designated initialisers, as CABSL calls options), it passes them
// on to the function whose body is the option's; states are labels, so every goto must name
// a state of the option; the blocks are compound statements; state_time, action_done... are
// values. Defaults are dropped (a syntax check needs the declarations only).
#pragma once
#include <algorithm>
#include <cmath>

struct MiniCabslContext {
  int state_time = 0;
  int option_time = 0;
  bool action_done = false;
  bool action_aborted = false;
};

// one joining macro per use: a macro is not expanded again inside its own expansion
#define MINI_CAT_(a, b) a##b
#define MINI_CAT(a, b) MINI_CAT_(a, b)
#define MINI_JOIN_(a, b) a##b
#define MINI_JOIN(a, b) MINI_JOIN_(a, b)
#define MINI_PASTE_(a, b) a##b
#define MINI_PASTE(a, b) MINI_PASTE_(a, b)
#define MINI_PASTE2_(a, b) a##b
#define MINI_PASTE2(a, b) MINI_PASTE2_(a, b)
#define MINI_COUNT(...) MINI_COUNT_(__VA_ARGS__, 24, 23, 22, 21, 20, 19, 18, 17, 16, 15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1)
#define MINI_COUNT_(_1, _2, _3, _4, _5, _6, _7, _8, _9, _10, _11, _12, _13, _14, _15, _16, _17, _18, _19, _20, _21, _22, _23, _24, count, ...) count
#define MINI_EACH(m, ...) MINI_JOIN(MINI_EACH_, MINI_COUNT(__VA_ARGS__))(m, __VA_ARGS__)
#define MINI_EACH_1(m, a) m(a)
#define MINI_EACH_2(m, a, ...) m(a) MINI_EACH_1(m, __VA_ARGS__)
#define MINI_EACH_3(m, a, ...) m(a) MINI_EACH_2(m, __VA_ARGS__)
#define MINI_EACH_4(m, a, ...) m(a) MINI_EACH_3(m, __VA_ARGS__)
#define MINI_EACH_5(m, a, ...) m(a) MINI_EACH_4(m, __VA_ARGS__)
#define MINI_EACH_6(m, a, ...) m(a) MINI_EACH_5(m, __VA_ARGS__)
#define MINI_EACH_7(m, a, ...) m(a) MINI_EACH_6(m, __VA_ARGS__)
#define MINI_EACH_8(m, a, ...) m(a) MINI_EACH_7(m, __VA_ARGS__)
#define MINI_EACH_9(m, a, ...) m(a) MINI_EACH_8(m, __VA_ARGS__)
#define MINI_EACH_10(m, a, ...) m(a) MINI_EACH_9(m, __VA_ARGS__)
#define MINI_EACH_11(m, a, ...) m(a) MINI_EACH_10(m, __VA_ARGS__)
#define MINI_EACH_12(m, a, ...) m(a) MINI_EACH_11(m, __VA_ARGS__)
#define MINI_EACH_13(m, a, ...) m(a) MINI_EACH_12(m, __VA_ARGS__)
#define MINI_EACH_14(m, a, ...) m(a) MINI_EACH_13(m, __VA_ARGS__)
#define MINI_EACH_15(m, a, ...) m(a) MINI_EACH_14(m, __VA_ARGS__)
#define MINI_EACH_16(m, a, ...) m(a) MINI_EACH_15(m, __VA_ARGS__)
#define MINI_EACH_17(m, a, ...) m(a) MINI_EACH_16(m, __VA_ARGS__)
#define MINI_EACH_18(m, a, ...) m(a) MINI_EACH_17(m, __VA_ARGS__)
#define MINI_EACH_19(m, a, ...) m(a) MINI_EACH_18(m, __VA_ARGS__)
#define MINI_EACH_20(m, a, ...) m(a) MINI_EACH_19(m, __VA_ARGS__)
#define MINI_EACH_21(m, a, ...) m(a) MINI_EACH_20(m, __VA_ARGS__)
#define MINI_EACH_22(m, a, ...) m(a) MINI_EACH_21(m, __VA_ARGS__)
#define MINI_EACH_23(m, a, ...) m(a) MINI_EACH_22(m, __VA_ARGS__)
#define MINI_EACH_24(m, a, ...) m(a) MINI_EACH_23(m, __VA_ARGS__)

// (type)(default) name: MINI_TYPE keeps the type, MINI_SKIP drops it, MINI_DROP the default
#define MINI_TYPE(...) __VA_ARGS__ MINI_DROP
#define MINI_SKIP(...) MINI_DROP
#define MINI_DROP(...)
#define MINI_PARAM(d) [[maybe_unused]] MINI_TYPE d,
#define MINI_FIELD(d) MINI_TYPE d;
#define MINI_ARG(d) _a.MINI_SKIP d,
#define MINI_NOARG(d) {},
#define MINI_PARAMS_args(...) MINI_EACH(MINI_PARAM, __VA_ARGS__)
#define MINI_FIELDS_args(...) MINI_EACH(MINI_FIELD, __VA_ARGS__)
#define MINI_FORWARD_args(...) MINI_EACH(MINI_ARG, __VA_ARGS__)
#define MINI_PARAMS_defs(...) MINI_EACH(MINI_PARAM, __VA_ARGS__)
#define MINI_FIELDS_defs(...) MINI_EACH(MINI_DROP, __VA_ARGS__)
#define MINI_FORWARD_defs(...) MINI_EACH(MINI_NOARG, __VA_ARGS__)
#define MINI_PARAMS_load(...) MINI_EACH(MINI_PARAM, __VA_ARGS__)
#define MINI_FIELDS_load(...) MINI_EACH(MINI_DROP, __VA_ARGS__)
#define MINI_FORWARD_load(...) MINI_EACH(MINI_NOARG, __VA_ARGS__)
#define MINI_PARAMS_vars(...) MINI_EACH(MINI_PARAM, __VA_ARGS__)
#define MINI_FIELDS_vars(...) MINI_EACH(MINI_DROP, __VA_ARGS__)
#define MINI_FORWARD_vars(...) MINI_EACH(MINI_NOARG, __VA_ARGS__)
#define MINI_PARAMS_MINI_NONE
#define MINI_FIELDS_MINI_NONE
#define MINI_FORWARD_MINI_NONE

#define option(...) MINI_CAT(MINI_OPTION_, MINI_COUNT(__VA_ARGS__))(__VA_ARGS__)
#define MINI_OPTION_1(name) void name([[maybe_unused]] MiniCabslContext _o = {})
#define MINI_OPTION_2(name, c1) MINI_OPTION_N(name, c1, MINI_NONE)
#define MINI_OPTION_3(name, c1, c2) MINI_OPTION_N(name, c1, c2)
#define MINI_OPTION_N(name, c1, c2) \
  struct name##_Args { MINI_PASTE(MINI_FIELDS_, c1) MINI_PASTE2(MINI_FIELDS_, c2) }; \
  void name(const name##_Args& _a = {}) { \
    name(MINI_PASTE(MINI_FORWARD_, c1) MINI_PASTE2(MINI_FORWARD_, c2) MiniCabslContext{}); \
  } \
  void name(MINI_PASTE(MINI_PARAMS_, c1) MINI_PASTE2(MINI_PARAMS_, c2) \
            [[maybe_unused]] MiniCabslContext _o)

#define initial_state(name) name:
#define state(name) name:
#define target_state(name) name:
#define aborted_state(name) name:
#define common_transition if (true)
#define transition if (true)
#define action if (true)
#define state_time (_o.state_time)
#define option_time (_o.option_time)
#define action_done (_o.action_done)
#define action_aborted (_o.action_aborted)
