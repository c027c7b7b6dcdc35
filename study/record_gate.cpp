#include "record_gate.hpp"

#include <cmath>

namespace bridgemc::study {

void RecordGate::Handed(int rank, const WorkItem& item) {
  for (int s : item.samples) {
    if (out_.emplace(Key(item.cell, s), rank).second) ++out_at_[rank];
  }
}

long RecordGate::OutAt(int rank) const {
  const auto it = out_at_.find(rank);
  return it == out_at_.end() ? 0 : it->second;
}

bool RecordGate::Accept(int rank, const storage::SampleRecord& r, std::string* why) {
  const std::string which =
      "cell " + std::to_string(r.cell_index) + ", sample " + std::to_string(r.sample_index);
  auto refuse = [&](const std::string& reason) {
    *why = "a record (" + which + ") from rank " + std::to_string(rank) + " was refused: " + reason;
    return false;
  };
  if (r.cell_index < 0 || r.cell_index >= cells_) return refuse("no such cell");
  const auto it = out_.find(Key(r.cell_index, r.sample_index));
  if (it == out_.end())
    return refuse("that sample is not out at any rank (never handed out, or returned already)");
  if (it->second != rank)
    return refuse("that sample was handed to rank " + std::to_string(it->second));
  const std::size_t n = r.ok ? static_cast<std::size_t>(effects_) : 0;
  for (const auto* v : {&r.daf, &r.dyn_max, &r.dyn_min, &r.sta_max, &r.sta_min}) {
    if (v->size() != n)
      return refuse(std::to_string(v->size()) + " values of an effect result where " +
                    (r.ok ? "the study has " + std::to_string(n) + " effects"
                          : std::string("a failed sample has none")));
  }
  if (r.parameters.size() != static_cast<std::size_t>(parameters_))
    return refuse(std::to_string(r.parameters.size()) + " drawn parameters where the study has " +
                  std::to_string(parameters_));
  if (r.ok) {
    // A run that produced NaN or infinity is a failure (the engine reports it as one); a
    // success carrying one is not a record of this program.
    for (const auto* v : {&r.daf, &r.dyn_max, &r.dyn_min, &r.sta_max, &r.sta_min}) {
      for (double x : *v)
        if (!std::isfinite(x)) return refuse("a successful sample with a non-finite result");
    }
    if (!r.error.empty()) return refuse("a successful sample with an error message");
  } else if (r.error.empty()) {
    return refuse("a failed sample without its reason");
  }
  out_.erase(it);
  --out_at_[rank];
  return true;
}

}  // namespace bridgemc::study
