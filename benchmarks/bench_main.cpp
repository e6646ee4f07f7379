// fdaqc_bench: one executable for every benchmark (docs/method.md §9). Each benchmark file defines
// one entry `int bench_<name>(int argc, char** argv)`; add yours to the table below.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "fdaqc/curve/dp.h"

int bench_registration(int argc, char** argv);
int bench_lbs(int argc, char** argv);
int bench_map(int argc, char** argv);
int bench_analysis(int argc, char** argv);
int bench_template(int argc, char** argv);

namespace {

struct Entry {
  const char* name;
  int (*run)(int, char**);
  const char* summary;
};

const Entry kEntries[] = {
    {"registration", bench_registration,
     "DP kernel and registrars on MPEG-7 pairs (docs/method.md §9)"},
    {"lbs", bench_lbs,
     "LBS analyse / factor / solve per Beltrami solver at 1k/5k/20k vertices (docs/method.md §9)"},
    {"map", bench_map,
     "whole FDA-QC map on shipped shapes, stages timed (registration, meshing, LBS, correction)"},
    {"analysis", bench_analysis,
     "whole pairwise analysis: 12/24/48 Kew leaves (time vs pairs) and 28 bee wings "
     "(docs/method.md §9)"},
    {"template", bench_template,
     "template-based FDA-QC (mean, one map per specimen, morphospace): 50/100/200 Kew leaves "
     "and 28 bee wings (docs/template.md)"},
};

// The first value of `key` in /proc/cpuinfo ("" where there is none, e.g. not Linux).
std::string cpuinfo(const std::string& key) {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.compare(0, key.size(), key) != 0) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const auto first = line.find_first_not_of(" \t", colon + 1);
    return first == std::string::npos ? "" : line.substr(first);
  }
  return "";
}

// Speed probe: median thread CPU time of one full-grid DP (N = 200, M = 7, a fixed random Gram).
// The same binary on the same cloud machine kind was measured at 0.72 and 1.47 ms per DP an
// hour apart (the host's clock and neighbours), so every run states its probe at the start and
// at the end, and figures of runs with different probes are compared after scaling.
double probe_dp_ms() {
  const int n = 200;
  std::mt19937 rng(1);
  std::normal_distribution<float> d(0.0f, 1.0f);
  std::vector<float> g(static_cast<std::size_t>(n) * n);
  for (auto& x : g) x = d(rng);
  const fdaqc::DpKernel kernel(7);
  fdaqc::DpWorkspace ws;
  fdaqc::DpPath path;
  kernel.solve(g.data(), n, n, nullptr, ws, path);  // warm-up, and the Gram in place
  std::vector<double> ms;
  for (int r = 0; r < 15; ++r) {
    timespec a{}, b{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &a);
    kernel.solve_prepared(n, nullptr, ws, path);
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &b);
    ms.push_back((b.tv_sec - a.tv_sec) * 1e3 + (b.tv_nsec - a.tv_nsec) * 1e-6);
  }
  std::nth_element(ms.begin(), ms.begin() + 7, ms.end());
  return ms[7];
}

// One line saying where the figures below come from: a figure without its machine cannot be
// compared (the same command differs by 2× between CPU generations of one cloud model name).
void print_machine() {
  const std::string model = cpuinfo("model name");
  const std::string family = cpuinfo("cpu family"), cpu_model = cpuinfo("model");
  const std::string mhz = cpuinfo("cpu MHz");
  double load = -1.0;
  std::ifstream("/proc/loadavg") >> load;
  std::printf("machine: %s", model.empty() ? "unknown CPU" : model.c_str());
  if (!family.empty()) std::printf(" (family %s, model %s)", family.c_str(), cpu_model.c_str());
  if (!mhz.empty()) std::printf(", %s MHz", mhz.c_str());
  std::printf(", %u logical CPUs, DP kernel %s", std::thread::hardware_concurrency(),
              fdaqc::DpKernel::isa_name(fdaqc::DpKernel().isa()));
  if (load >= 0.0) std::printf(", load average %.2f at the start", load);
  std::printf("; speed probe: one DP (N = 200, M = 7) %.3f ms\n\n", probe_dp_ms());
}

void usage() {
  std::printf("usage: fdaqc_bench <benchmark> [options]\n\nbenchmarks:\n");
  for (const Entry& e : kEntries) std::printf("  %-14s %s\n", e.name, e.summary);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "--help")) {
    usage();
    return argc < 2 ? 1 : 0;
  }
  for (const Entry& e : kEntries)
    if (std::string(argv[1]) == e.name) {
      print_machine();
      const int status = e.run(argc - 1, argv + 1);
      std::printf("\nspeed probe at the end: one DP (N = 200, M = 7) %.3f ms\n", probe_dp_ms());
      return status;
    }
  std::fprintf(stderr, "unknown benchmark '%s'\n", argv[1]);
  usage();
  return 1;
}
