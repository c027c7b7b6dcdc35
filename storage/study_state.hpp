// The lifecycle state of a study (study/lifecycle.hpp has the state machine): one enum, and one
// table that gives each state its name in the file, in JSON and in print.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace bridgemc::storage {

enum class StudyState { kPending, kRunning, kInterrupted, kComplete };

struct StudyStateName {
  StudyState state;
  const char* name;
};
inline constexpr StudyStateName kStudyStates[] = {{StudyState::kPending, "pending"},
                                                  {StudyState::kRunning, "running"},
                                                  {StudyState::kInterrupted, "interrupted"},
                                                  {StudyState::kComplete, "complete"}};

inline const char* StateName(StudyState s) {
  for (const auto& e : kStudyStates) {
    if (e.state == s) return e.name;
  }
  return "?";
}

// nullopt for a name that is not a state (a damaged file).
inline std::optional<StudyState> ParseStudyState(std::string_view name) {
  for (const auto& e : kStudyStates) {
    if (name == e.name) return e.state;
  }
  return std::nullopt;
}

}  // namespace bridgemc::storage
