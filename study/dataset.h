// Blur datasets on disk (docs/dataset.md): plan, render (resumable, shardable, safe against
// crashes and duplicate workers), status, verify and a Slurm job-array script. Every item is a pure
// function of (spec, item id): the same bytes from any shard count, worker count or machine.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "study/dataset_spec.h"

namespace sweep::study {

inline constexpr const char* kDatasetSchema = "sweep-dataset/1";

struct PlanOptions {
  int shards = 1;
  std::optional<int64_t> items;       // keep the first N items
};
// Writes DS/dataset.json and DS/plan.jsonl (nothing rendered). DS must not hold another plan.
void plan_dataset(const std::string& spec_file, const std::vector<std::string>& overrides, const std::string& ds,
                  const PlanOptions& opts);

struct RenderShardOptions {
  std::optional<int> shard;           // unset: every shard
  int workers = 1;                    // items rendered at once
  int threads = 0;                    // in all (0: all cores), shared out among the workers
  std::function<void(const std::string&)> progress;
};
struct RenderShardResult {
  int rendered = 0, already_done = 0, adopted = 0;  // adopted: a finished folder without its manifest line
  double cpu_seconds = 0, render_cpu_seconds = 0;   // all, and the bare renders' own
};
RenderShardResult render_dataset(const std::string& ds, const RenderShardOptions& opts);

// The shard a process renders: --shard, else SLURM_ARRAY_TASK_ID, else JOB_COMPLETION_INDEX.
std::optional<int> shard_from_environment();

struct ShardStatus {
  int shard = 0, planned = 0, done = 0, missing = 0, corrupt = 0;
};
struct DatasetStatus {
  std::vector<ShardStatus> shards;
  std::string resubmit_array;  // "1,3" (shards with missing or corrupt items), "" if none
};
DatasetStatus dataset_status(const std::string& ds);  // sizes only; verify() re-hashes

struct VerifyResult {
  int items = 0, files = 0;
  std::vector<std::string> problems;  // one line each
};
VerifyResult verify_dataset(const std::string& ds);

struct SlurmOptions {
  std::optional<int> parallel;
  std::string time = "04:00:00", partition;
  int cpus_per_task = 0;  // 0: not set
};
// Writes DS/slurm/render.sbatch and returns its path.
std::string write_slurm_script(const std::string& ds, const std::string& sweep_binary, const SlurmOptions& opts);

}  // namespace sweep::study
