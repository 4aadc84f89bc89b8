#pragma once
// The exit codes every `dockplan` subcommand uses, and the text its --help shows for them.

namespace dockplan::apps {

inline constexpr int kExitOk = 0;       ///< done, and the answer is yes
inline constexpr int kExitError = 1;    ///< a bad value, a missing or malformed file, a failed run
inline constexpr int kExitUsage = 2;    ///< the command line does not parse, or no service answered
inline constexpr int kExitNo = 3;       ///< answered, and the answer is no
inline constexpr int kExitNoRegion = 4; ///< plan: the direction has no guaranteed region

/// The footer of every subcommand's --help (and of `dockplan --help`).
inline constexpr const char* kExitCodesHelp =
    "Exit codes (the same for every dockplan command):\n"
    "  0  done: a result (a plan, a pose, a motion, a docking, a measurement)\n"
    "  1  error: a bad value, a missing or malformed file, a failed run; stderr names it\n"
    "  2  usage: the command line does not parse (unknown flag, missing or extra value, not a\n"
    "     number, not one of the choices), or no service answered (plan, plan-bench, command)\n"
    "  3  answered no: outside the study or an error reply (plan), refused (command), not\n"
    "     docked (sim), no docking pose (ik), no motion within the limits (motion)\n"
    "  4  plan: the direction has no guaranteed region";

}  // namespace dockplan::apps
