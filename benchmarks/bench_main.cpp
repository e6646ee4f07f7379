// fdaqc_bench: one executable for every benchmark (docs/method.md §9). Each benchmark file defines
// one entry `int bench_<name>(int argc, char** argv)`; add yours to the table below.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>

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
  std::printf("\n\n");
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
      return e.run(argc - 1, argv + 1);
    }
  std::fprintf(stderr, "unknown benchmark '%s'\n", argv[1]);
  usage();
  return 1;
}
