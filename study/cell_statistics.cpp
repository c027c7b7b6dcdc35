#include "cell_statistics.hpp"

#include <algorithm>
#include <map>

#include "daf_statistics.hpp"

namespace bridgemc::study {

std::vector<storage::StatsRow> ComputeStatistics(storage::StudyStore& store,
                                                 const std::vector<int>* only) {
  const std::size_t np = store.reader().Effects().size();
  std::vector<storage::CellRow> cells = store.reader().Cells();
  if (only) {
    std::erase_if(cells, [&](const storage::CellRow& c) {
      return std::find(only->begin(), only->end(), c.cell_index) == only->end();
    });
  }
  auto row = [&](int cell_index, std::size_t p, const std::vector<double>& values) {
    storage::StatsRow r;
    static_cast<storage::DafStatistics&>(r) = Summarise(values);
    r.cell_index = cell_index;
    r.effect_index = static_cast<int>(p);
    return r;
  };
  // Every cell's rows, in cell order, those of a cell without samples n = 0; then each cell's
  // from its samples, one cell's samples in memory at a time.
  std::vector<storage::StatsRow> rows;
  std::map<int, std::size_t> position;  // cell_index -> its place in `cells`
  for (std::size_t c = 0; c < cells.size(); ++c) {
    position[cells[c].cell_index] = c;
    for (std::size_t p = 0; p < np; ++p) rows.push_back(row(cells[c].cell_index, p, {}));
  }
  auto visit = [&](int cell_index, const std::vector<storage::StudyReader::StoredSample>& samples) {
    const auto it = position.find(cell_index);
    if (it == position.end()) return;
    const storage::CellRow& cell = cells[it->second];
    std::vector<std::vector<double>> values(np);
    for (const auto& s : samples) {
      if (!s.ok || (cell.n_used >= 0 && s.index >= cell.n_used)) continue;
      for (std::size_t p = 0; p < np; ++p) values[p].push_back(s.daf[p]);
    }
    for (std::size_t p = 0; p < np; ++p) rows[it->second * np + p] = row(cell_index, p, values[p]);
  };
  if (!only) {
    store.reader().ForEachCellSamples(visit);
  } else {
    for (const storage::CellRow& c : cells) store.reader().ForEachCellSamples(visit, c.cell_index);
  }
  return rows;
}

void UpdateStatistics(storage::StudyStore& store, const std::vector<int>& skip) {
  if (skip.empty()) {
    store.writer().ReplaceStatistics(ComputeStatistics(store));
    return;
  }
  std::vector<int> rest;
  for (const storage::CellRow& c : store.reader().Cells())
    if (std::find(skip.begin(), skip.end(), c.cell_index) == skip.end())
      rest.push_back(c.cell_index);
  store.writer().ReplaceStatistics(ComputeStatistics(store, &rest), &rest);
}

}  // namespace bridgemc::study
