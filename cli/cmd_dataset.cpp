// `sweep dataset plan SPEC -o DS [--shards N] [--items N] [--set PATH=VALUE ...]`
// `sweep dataset render DS [--shard K] [--workers W] [--threads T] [--quiet]`
// `sweep dataset status DS`, `sweep dataset verify DS`
// `sweep dataset slurm DS [--parallel P] [--time HH:MM:SS] [--partition NAME] [--cpus-per-task C] [--submit]`
// EXR blur datasets (study/dataset.h, docs/dataset.md): every item reproducible bit for bit from
// (spec, item id), for any shard count, worker count and after any crash.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/command.h"
#include "renderer/error.h"
#include "study/dataset.h"

namespace sweep {
namespace {

struct Opts {
  std::string spec, ds, time = "04:00:00", partition;
  std::vector<std::string> sets;
  int shards = 1, shard = -1, workers = 1, threads = 0, parallel = 0, cpus = 0;
  long long items = 0;
  bool quiet = false, submit = false;
};

std::string self_binary() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("sweep") : p.string();
}

int status(const Opts& o) {
  study::DatasetStatus s = study::dataset_status(o.ds);
  int done = 0, planned = 0;
  std::printf("%-6s %8s %8s %8s %8s\n", "shard", "planned", "done", "missing", "corrupt");
  for (auto& sh : s.shards) {
    std::printf("%-6d %8d %8d %8d %8d\n", sh.shard, sh.planned, sh.done, sh.missing, sh.corrupt);
    done += sh.done, planned += sh.planned;
  }
  std::printf("%d of %d items done\n", done, planned);
  if (!s.resubmit_array.empty()) std::printf("resubmit: sbatch --array=%s %s/slurm/render.sbatch\n", s.resubmit_array.c_str(), o.ds.c_str());
  return kExitOk;
}

int verify(const Opts& o) {
  study::VerifyResult v = study::verify_dataset(o.ds);
  for (auto& p : v.problems) std::fprintf(stderr, "sweep: dataset verify: %s\n", p.c_str());
  std::printf("%d items, %d files checked, %zu problems\n", v.items, v.files, v.problems.size());
  return v.problems.empty() ? kExitOk : 1;
}

int slurm(const Opts& o) {
  study::SlurmOptions so;
  if (o.parallel > 0) so.parallel = o.parallel;
  so.time = o.time, so.partition = o.partition, so.cpus_per_task = o.cpus;
  for (char c : so.time)
    if (!(std::isdigit((unsigned char)c) || c == ':' || c == '-')) throw InputError("--time: expected [D-]HH:MM:SS, got \"" + so.time + "\"");
  for (char c : so.partition)
    if (!(std::isalnum((unsigned char)c) || c == '_' || c == '-' || c == ',')) throw InputError("--partition: unexpected character in \"" + so.partition + "\"");
  std::string path = study::write_slurm_script(o.ds, self_binary(), so);
  std::printf("wrote %s\n", path.c_str());
  if (o.submit) {
    std::string cmd = "sbatch --parsable '" + path + "'";
    FILE* p = ::popen(cmd.c_str(), "r");
    if (!p) throw InputError("sbatch: cannot run");
    char buf[256] = {0};
    std::string out;
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    int rc = ::pclose(p);
    if (rc != 0) throw InputError("sbatch failed (exit " + std::to_string(WEXITSTATUS(rc)) + ")");
    while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
    std::printf("submitted job %s\n", out.c_str());
  }
  return kExitOk;
}

CommandRegistration reg("dataset", "Plan, render, check and verify EXR blur datasets (locally or on Slurm)", [](CLI::App& app) {
  auto o = std::make_shared<Opts>();
  app.require_subcommand(1);
  auto* plan = app.add_subcommand("plan", "Write DS/dataset.json and DS/plan.jsonl from a spec (nothing rendered)");
  plan->add_option("spec", o->spec, "Dataset spec (JSON, docs/dataset.md)")->required();
  plan->add_option("-o,--output", o->ds, "Dataset folder")->required();
  plan->add_option("--shards", o->shards, "Number of shards (item i goes to shard i % N)")->check(in_range(1, 1000000))->capture_default_str();
  plan->add_option("--items", o->items, "Keep only the first N items")->check(in_range(1, 1000000000));
  plan->add_option("--set", o->sets, "Override a spec value by its JSON path")->take_all();
  auto* render = app.add_subcommand("render", "Render the items of a shard (or all) that are not complete");
  render->add_option("ds", o->ds, "Dataset folder")->required();
  render->add_option("--shard", o->shard, "Shard (default: SLURM_ARRAY_TASK_ID, JOB_COMPLETION_INDEX, else all)")->check(in_range(0, 1000000));
  render->add_option("--workers", o->workers, "Items rendered at once")->check(in_range(1, 256))->capture_default_str();
  render->add_option("--threads", o->threads, "Threads in all (0: all cores)")->check(in_range(0, kMaxThreads));
  render->add_flag("--quiet", o->quiet, "No progress lines");
  auto* st = app.add_subcommand("status", "Done / missing / corrupt items per shard, and the --array list to resubmit");
  st->add_option("ds", o->ds, "Dataset folder")->required();
  auto* ve = app.add_subcommand("verify", "Re-hash every file against the manifest (exit 1 on a mismatch)");
  ve->add_option("ds", o->ds, "Dataset folder")->required();
  auto* sl = app.add_subcommand("slurm", "Write DS/slurm/render.sbatch (a job array over the shards); --submit runs sbatch");
  sl->add_option("ds", o->ds, "Dataset folder")->required();
  sl->add_option("--parallel", o->parallel, "At most P array tasks at once (%P)")->check(in_range(1, 1000000))->default_str("no limit");
  sl->add_option("--time", o->time, "Time limit per task")->capture_default_str();
  sl->add_option("--partition", o->partition, "Slurm partition");
  sl->add_option("--cpus-per-task", o->cpus, "CPUs per array task")->check(in_range(1, 4096));
  sl->add_flag("--submit", o->submit, "Run sbatch and print the job id");
  return [o, plan, render, st, ve]() {  // the slurm subcommand is whichever none of these is
    if (plan->parsed()) {
      study::PlanOptions po;
      po.shards = o->shards;
      if (o->items > 0) po.items = o->items;
      study::plan_dataset(o->spec, o->sets, o->ds, po);
      std::printf("planned %s\n", o->ds.c_str());
      return kExitOk;
    }
    if (render->parsed()) {
      study::RenderShardOptions ro;
      if (o->shard >= 0) ro.shard = o->shard;
      else ro.shard = study::shard_from_environment();
      ro.workers = o->workers, ro.threads = o->threads;
      const std::string tag = ro.shard ? "shard " + std::to_string(*ro.shard) : std::string("all shards");
      if (!o->quiet) ro.progress = [tag](const std::string& l) { std::fprintf(stderr, "dataset %s: %s\n", tag.c_str(), l.c_str()); };
      study::RenderShardResult r = study::render_dataset(o->ds, ro);
      if (!o->quiet)
        std::printf("%s: %d rendered, %d already done, %d adopted, %.1f CPU-s\n", tag.c_str(), r.rendered, r.already_done, r.adopted, r.cpu_seconds);
      return kExitOk;
    }
    if (st->parsed()) return status(*o);
    if (ve->parsed()) return verify(*o);
    return slurm(*o);
  };
});

}  // namespace
}  // namespace sweep
