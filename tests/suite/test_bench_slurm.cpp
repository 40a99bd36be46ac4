// The smoke suite through Slurm: a single-node cluster from Debian's packages (munge,
// slurmctld, slurmd) started in a temporary folder with its own munge key and socket and a
// generated slurm.conf, `pgdvio bench --slurm DIR --submit`, then `bench --collect DIR`; the
// accuracy table must equal that of the same suite run locally. Skips with the reason where the
// daemons cannot be started (not root, packages missing, a daemon that does not come up).
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <thread>

#include "suite_test_util.hpp"

namespace pgdvio::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// A TCP port nobody listens on now (the kernel's choice for port 0).
int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  int port = 0;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0)
    port = ntohs(a.sin_port);
  ::close(fd);
  return port;
}

/// munged + slurmctld + slurmd with every path under one folder; stopped by the destructor.
class LocalSlurm {
 public:
  explicit LocalSlurm(fs::path dir) : dir_(std::move(dir)) {}
  ~LocalSlurm() { stop(); }

  /// "" when the node is up and idle, else why not.
  std::string start() {
    if (::geteuid() != 0) return "needs root (slurmd and munged run as root in this test)";
    for (const char* b : {"/usr/sbin/munged", "/usr/sbin/mungekey", "/usr/sbin/slurmctld", "/usr/sbin/slurmd",
                          "/usr/bin/sbatch", "/usr/bin/squeue", "/usr/bin/sinfo", "/usr/bin/scontrol"})
      if (!fs::exists(b)) return std::string(b) + " is not installed (Debian: munge, slurmctld, slurmd, slurm-client)";
    fs::create_directories(dir_ / "state");
    fs::create_directories(dir_ / "spool");
    fs::permissions(dir_, fs::perms::owner_all);
    const std::string d = dir_.string();
    if (shell("/usr/sbin/mungekey --create --keyfile=" + d + "/munge.key").code != 0) return "mungekey failed";
    munge_started_ = shell("/usr/sbin/munged --force --socket=" + d + "/munge.sock --key-file=" + d +
                           "/munge.key --log-file=" + d + "/munged.log --pid-file=" + d +
                           "/munged.pid --seed-file=" + d + "/munged.seed")
                         .code == 0;
    if (!munge_started_) return "munged did not start: " + read_text(dir_ / "munged.log");
    write_config();
    ::setenv("SLURM_CONF", (dir_ / "slurm.conf").c_str(), 1);
    slurm_started_ = true;
    if (shell("/usr/sbin/slurmctld -c -f " + d + "/slurm.conf").code != 0)
      return "slurmctld did not start: " + read_text(dir_ / "slurmctld.log");
    if (shell("/usr/sbin/slurmd -N localhost -f " + d + "/slurm.conf").code != 0)
      return "slurmd did not start: " + read_text(dir_ / "slurmd.log");
    for (int i = 0; i < 60; ++i) {
      if (shell("/usr/bin/sinfo -h -o %T").out.find("idle") != std::string::npos) return "";
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
    return "the node did not become idle in 30 s: " + read_text(dir_ / "slurmd.log");
  }

  void stop() {
    if (slurm_started_) {
      shell("/usr/bin/scontrol shutdown");
      kill_pid_file(dir_ / "slurmd.pid");
      kill_pid_file(dir_ / "slurmctld.pid");
      slurm_started_ = false;
    }
    if (munge_started_) {
      shell("/usr/sbin/munged -s --socket=" + (dir_ / "munge.sock").string());
      munge_started_ = false;
    }
  }

 private:
  void write_config() const {
    const std::string d = dir_.string();
    std::ofstream(dir_ / "slurm.conf")
        << "ClusterName=pgdviotest\nSlurmctldHost=localhost\n"
        << "SlurmctldPort=" << free_port() << "\nSlurmdPort=" << free_port() << "\n"
        << "AuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket=" << d << "/munge.sock\n"
        << "SlurmUser=root\nSlurmdUser=root\n"
        << "StateSaveLocation=" << d << "/state\nSlurmdSpoolDir=" << d << "/spool\n"
        << "SlurmctldPidFile=" << d << "/slurmctld.pid\nSlurmdPidFile=" << d << "/slurmd.pid\n"
        << "SlurmctldLogFile=" << d << "/slurmctld.log\nSlurmdLogFile=" << d << "/slurmd.log\n"
        << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
        << "SelectType=select/cons_tres\nSelectTypeParameters=CR_CPU\nSchedulerType=sched/backfill\n"
        << "MpiDefault=none\nReturnToService=2\nJobAcctGatherType=jobacct_gather/none\n"
        << "AccountingStorageType=accounting_storage/none\nSlurmdParameters=config_overrides\n"
        << "NodeName=localhost CPUs=2 State=UNKNOWN\n"
        << "PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP\n";
  }
  /// A daemon this test started that `scontrol shutdown` left running.
  static void kill_pid_file(const fs::path& f) {
    for (int i = 0; i < 20 && fs::exists(f); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(250));
    if (!fs::exists(f)) return;
    const pid_t pid = std::atoi(read_text(f).c_str());
    if (pid > 1) ::kill(pid, SIGTERM);
  }

  fs::path dir_;
  bool munge_started_ = false, slurm_started_ = false;
};

std::string accuracy_of(const fs::path& out) { return table_starting(read_text(out / "tables.md"), "| Sequence"); }

bool queue_empty() {
  const ShellResult r = shell("/usr/bin/squeue -h -o %i");
  return r.code == 0 && r.out.find_first_not_of(" \n") == std::string::npos;
}

TEST(BenchSlurm, SmokeSuiteOnASingleNodeClusterEqualsTheLocalRun) {
  const TempDir tmp;
  LocalSlurm slurm(tmp.path() / "slurm-cluster");
  const std::string why = slurm.start();
  if (!why.empty()) GTEST_SKIP() << "Slurm test skipped: " << why;
  std::printf("Slurm test: single-node cluster up (slurmctld + slurmd + munged in %s)\n",
              (tmp.path() / "slurm-cluster").c_str());
  const std::string suite = std::string(PGDVIO_SOURCE_DIR) + "/bench/suites/smoke.yaml";
  const std::string err = (tmp.path() / "err.txt").string();
  const fs::path local = tmp.path() / "local", cluster = tmp.path() / "cluster";
  ASSERT_EQ(run_pgdvio("bench --suite " + suite + " --out " + local.string() + " --jobs 2", err).code, 0)
      << read_text(err);

  const ShellResult sub = run_pgdvio("bench --suite " + suite + " --slurm " + cluster.string() + " --submit", err);
  ASSERT_EQ(sub.code, 0) << read_text(err);
  EXPECT_NE(read_text(cluster / "slurm/runs.sbatch").find("#SBATCH --array=0-11\n"), std::string::npos);
  EXPECT_NE(read_text(cluster / "slurm/make-sequences.sbatch").find("#SBATCH --array=0-2\n"), std::string::npos);
  const auto t0 = std::chrono::steady_clock::now();
  while (!queue_empty()) {
    ASSERT_LT(std::chrono::steady_clock::now() - t0, std::chrono::minutes(15)) << "jobs did not finish";
    std::this_thread::sleep_for(std::chrono::seconds(2));
  }
  // Every task ran under Slurm and left its log; every run its result.
  std::size_t logs = 0;
  for (const auto& e : fs::directory_iterator(cluster / "slurm/logs")) logs += e.path().extension() == ".out";
  EXPECT_EQ(logs, 3u + 12u);
  ASSERT_EQ(run_pgdvio("bench --collect " + cluster.string(), err).code, 0) << read_text(err);
  const json plan = json::parse(read_text(cluster / "plan.json"));
  for (const json& r : plan["runs"]) EXPECT_TRUE(fs::exists(fs::path(r["dir"].get<std::string>()) / "result.json"));

  // The same accuracy table and medians; timings differ from run to run, their layout does not.
  const std::string table = accuracy_of(local);
  ASSERT_FALSE(table.empty());
  EXPECT_EQ(accuracy_of(cluster), table);
  const json a = json::parse(read_text(local / "results.json")), b = json::parse(read_text(cluster / "results.json"));
  ASSERT_EQ(a["rows"].size(), b["rows"].size());
  for (std::size_t i = 0; i < a["rows"].size(); ++i)
    for (std::size_t c = 0; c < a["rows"][i]["cells"].size(); ++c)
      EXPECT_EQ(a["rows"][i]["cells"][c]["rmse_ok_m"], b["rows"][i]["cells"][c]["rmse_ok_m"]);
  const std::string timing_a = read_text(local / "tables.md"), timing_b = read_text(cluster / "tables.md");
  EXPECT_EQ(timing_a.substr(0, timing_a.find("| office")), timing_b.substr(0, timing_b.find("| office")));
  std::printf("Slurm test ran: %zu tasks through sbatch; tables equal\n%s", logs, table.c_str());
}

}  // namespace
}  // namespace pgdvio::test
