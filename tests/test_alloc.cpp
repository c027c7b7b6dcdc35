// No heap allocation in the time loop: a run of twice the steps allocates exactly as often.
#include <atomic>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <new>

#include "engine_cases.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

TEST_CASE("the time loop does not allocate", "[unit]") {
  // Setup (result vectors, labels) allocates a fixed number of times per run; the loop must add
  // nothing per step. 100 km/h and 50 km/h differ by 3041 steps.
  for (bridgemc::Coupling coupling :
       {bridgemc::Coupling::kDirect, bridgemc::Coupling::kIterative}) {
    bridgemc::CaseConfig c = testcase::Paper();
    c.solver.coupling = coupling;
    c.contact.model = bridgemc::ContactModel::kUnilateral;
    testcase::Runner run(c);
    const bridgemc::RoadSample road = bridgemc::DrawRoadSample(
        c.road, run.runner.terms(), c.road.EffectiveAr(), bridgemc::SampleRandom(1, 0, 0));
    run.Run(100.0, road);  // warm the workspace
    long before = g_allocations;
    const auto fast = run.Run(100.0, road);
    const long fast_allocs = g_allocations - before;
    before = g_allocations;
    const auto slow = run.Run(50.0, road);
    const long slow_allocs = g_allocations - before;
    REQUIRE(slow.steps > fast.steps + 3000);
    CHECK(fast_allocs == slow_allocs);
    CHECK(fast_allocs < 100);
  }
}

TEST_CASE("a batch's time loop does not allocate either", "[unit]") {
  bridgemc::CaseConfig c = testcase::Paper();
  testcase::Runner run(c);
  std::vector<bridgemc::RoadSample> roads;
  for (int i = 0; i < 16; ++i)
    roads.push_back(bridgemc::DrawRoadSample(c.road, run.runner.terms(), c.road.EffectiveAr(),
                                             bridgemc::SampleRandom(1, 0, i)));
  std::vector<bridgemc::RunSummary> out(16);
  auto batch = [&](double kmh) { run.runner.RunBatch(*run.crossing, kmh, roads, &run.ws, out); };
  batch(100.0);  // warm the workspace
  long before = g_allocations;
  batch(100.0);
  const long fast = g_allocations - before;
  const long fast_steps = out[0].steps;
  before = g_allocations;
  batch(50.0);
  const long slow = g_allocations - before;
  REQUIRE(out[0].steps > fast_steps + 3000);
  CHECK(fast == slow);
}
