// scripts/slurm/batch.sbatch on a real Slurm (issue 15): a throwaway one-node cluster (its own munged on its own
// socket, slurmctld and slurmd with their own slurm.conf, state, spool and logs, all under a temporary folder and on
// free ports) runs the job array over a few tiny takes; the merge of its shards must be the single-process batch's
// summary and outputs. Needs root and Debian's slurm-wlm and munge (scripts/install-deps.sh); skips with a message
// otherwise. Every daemon the test starts is stopped by a guard, also when an assertion fails.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "core/util/text_file.h"
#include "support/test_support.h"
#include "support/tiny_rig.h"

namespace blendmap {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string which(const std::string& tool) {
  for (const char* dir : {"/usr/sbin", "/usr/bin", "/usr/local/sbin", "/usr/local/bin", "/sbin", "/bin"})
    if (access((std::string(dir) + "/" + tool).c_str(), X_OK) == 0) return std::string(dir) + "/" + tool;
  return "";
}

int freePort() {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  int port = -1;
  if (bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      getsockname(s, reinterpret_cast<sockaddr*>(&a), &len) == 0)
    port = ntohs(a.sin_port);
  close(s);
  return port;
}

/// The daemons this test started; each is stopped (SIGTERM, then SIGKILL after 5 s) and reaped when the guard goes.
class DaemonGuard {
 public:
  ~DaemonGuard() {
    for (auto it = pids_.rbegin(); it != pids_.rend(); ++it) stop(*it);
  }
  /// Starts argv[0] (a full path) in its own process group, stdout and stderr into `log`, with SLURM_CONF = `conf`.
  pid_t start(const std::vector<std::string>& argv, const std::string& log, const std::string& conf) {
    const pid_t pid = fork();
    if (pid == 0) {
      setpgid(0, 0);
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      if (fd >= 0) dup2(fd, 1), dup2(fd, 2);
      setenv("SLURM_CONF", conf.c_str(), 1);
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      execv(args[0], args.data());
      _exit(127);
    }
    if (pid > 0) pids_.push_back(pid);
    return pid;
  }
  /// Whether the daemon is still running (not exited).
  bool running(pid_t pid) { return waitpid(pid, nullptr, WNOHANG) == 0; }

 private:
  static void stop(pid_t pid) {
    kill(pid, SIGTERM);
    const auto t0 = Clock::now();
    while (waitpid(pid, nullptr, WNOHANG) == 0) {
      if (Clock::now() - t0 > std::chrono::seconds(5)) {
        kill(-pid, SIGKILL);
        kill(pid, SIGKILL);
        waitpid(pid, nullptr, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    kill(-pid, SIGKILL);  // anything left in its process group (job steps)
  }
  std::vector<pid_t> pids_;
};

template <class F>
bool waitFor(F&& ready, double seconds) {
  const auto t0 = Clock::now();
  while (!ready()) {
    if (std::chrono::duration<double>(Clock::now() - t0).count() > seconds) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return true;
}

std::string logs(const fs::path& dir) {
  std::string out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".log" || e.path().extension() == ".out")
      out += "---- " + e.path().filename().string() + "\n" + test::slurp(e.path()) + "\n";
  return out;
}

TEST(SlurmBatch, JobArrayShardsMergeToTheSingleProcessBatch) {
  if (geteuid() != 0) GTEST_SKIP() << "the Slurm test starts slurmctld, slurmd and munged: it runs as root only";
  const std::string munged = which("munged"), ctld = which("slurmctld"), slurmd = which("slurmd"),
                    sbatch = which("sbatch"), squeue = which("squeue"), sinfo = which("sinfo");
  if (munged.empty() || ctld.empty() || slurmd.empty() || sbatch.empty() || squeue.empty() || sinfo.empty())
    GTEST_SKIP() << "Slurm or munge is not installed (apt-get install slurm-wlm munge; scripts/install-deps.sh)";
  const auto tStart = Clock::now();
  test::TempDir tmp("blendmap-slurm");
  const fs::path T = tmp.path();
  chmod(T.c_str(), 0755);  // munged checks the socket's folder; the job runs as root anyway
  for (const char* d : {"state", "spool", "log", "work"}) fs::create_directories(T / d);
  DaemonGuard daemons;

  // munged with its own key and socket.
  test::spit(T / "munge.key", std::string(1024, 'k') + std::to_string(getpid()));
  chmod((T / "munge.key").c_str(), 0400);
  const std::string socket = (T / "munge.sock").string();
  const std::string conf = (T / "slurm.conf").string();
  daemons.start({munged, "-F", "-f", "--key-file=" + (T / "munge.key").string(), "--socket=" + socket,
                 "--pid-file=" + (T / "munged.pid").string(), "--log-file=" + (T / "log/munged.log").string(),
                 "--seed-file=" + (T / "munged.seed").string()},
                (T / "log/munged.out").string(), conf);
  ASSERT_TRUE(waitFor([&] { return fs::exists(socket); }, 10)) << "munged did not start\n" << logs(T / "log");

  char host[256] = {};
  gethostname(host, sizeof host - 1);
  std::string node = host;
  node = node.substr(0, node.find('.'));
  const int ctldPort = freePort(), slurmdPort = freePort();
  ASSERT_GT(ctldPort, 0);
  const std::string t = T.string();
  test::spit(conf,
             "ClusterName=blendmaptest\n"
             "SlurmctldHost=" +
                 node +
                 "(127.0.0.1)\n"
                 "SlurmctldPort=" +
                 std::to_string(ctldPort) +
                 "\n"
                 "SlurmdPort=" +
                 std::to_string(slurmdPort) +
                 "\n"
                 "AuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket=" +
                 socket +
                 "\n"
                 "SlurmUser=root\nSlurmdUser=root\n"
                 "StateSaveLocation=" +
                 t + "/state\nSlurmdSpoolDir=" + t +
                 "/spool\n"
                 "SlurmctldPidFile=" +
                 t + "/slurmctld.pid\nSlurmdPidFile=" + t +
                 "/slurmd.pid\n"
                 "SlurmctldLogFile=" +
                 t + "/log/slurmctld.log\nSlurmdLogFile=" + t +
                 "/log/slurmd.log\n"
                 "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\nJobAcctGatherType=jobacct_gather/none\n"
                 "AccountingStorageType=accounting_storage/none\nJobCompType=jobcomp/none\nMpiDefault=none\n"
                 "SchedulerType=sched/builtin\nSelectType=select/cons_tres\nSelectTypeParameters=CR_CPU\n"
                 "ReturnToService=2\nInactiveLimit=0\nMinJobAge=300\n"
                 "NodeName=" +
                 node +
                 " NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN\n"
                 "PartitionName=blendmap Nodes=" +
                 node + " Default=YES MaxTime=INFINITE State=UP\n");
  const pid_t ctldPid = daemons.start({ctld, "-D", "-i", "-f", conf}, t + "/log/slurmctld.out", conf);
  const pid_t slurmdPid = daemons.start({slurmd, "-D", "-N", node, "-f", conf}, t + "/log/slurmd.out", conf);
  const std::string env = "SLURM_CONF='" + conf + "' ";
  ASSERT_TRUE(waitFor(
      [&] {
        const auto r = test::runCommand(env + sinfo + " -h -o %T");
        return r.exitCode == 0 && r.output.find("idle") != std::string::npos;
      },
      30))
      << "the node did not come up (slurmctld " << (daemons.running(ctldPid) ? "running" : "exited") << ", slurmd "
      << (daemons.running(slurmdPid) ? "running" : "exited") << ")\n"
      << logs(T / "log");

  // Four tiny takes and a broken one, by manifest.
  const std::string rig = test::writeTinyRig(t + "/rig");
  for (int i = 0; i < 4; ++i) test::writeTinyTake(t + "/take" + std::to_string(i) + ".csv", 20 + 5 * i);
  test::spit(T / "broken.csv", "frame,marker,x,y,z\n0,v1,nan\n");
  test::spit(T / "takes.csv",
             "take,name,solver\ntake0.csv,t0,\ntake1.csv,t1,independent\ntake2.csv,t2,\n"
             "take3.csv,t3,\nbroken.csv,broken,\n");
  const std::string args =
      " --manifest '" + t + "/takes.csv' --rig '" + rig + "' --rig-cache '" + t + "/cache' --kt 0.2";
  const std::string script = test::sourceDir() + "/scripts/slurm/batch.sbatch";
  const auto submitted =
      test::runCommand(env + "BLENDMAP='" + test::cliPath() + "' " + sbatch + " --parsable --array=0-2 --chdir='" + t +
                       "/work' '" + script + "'" + args + " --out '" + t + "/sharded'");
  ASSERT_EQ(submitted.exitCode, 0) << submitted.output << logs(T / "log");
  const std::string job = submitted.output.substr(0, submitted.output.find_first_of(";\n"));
  ASSERT_FALSE(job.empty()) << submitted.output;
  // Cancels the array if the test leaves early (an assertion, a timeout), before the guard stops the daemons, so no
  // job step outlives the cluster.
  struct Cancel {
    std::string command;
    ~Cancel() { test::runCommand(command); }
  } cancel{env + which("scancel") + " " + job};
  ASSERT_TRUE(waitFor(
      [&] {
        const auto r = test::runCommand(env + squeue + " -h -j " + job);
        return r.exitCode == 0 && r.output.find_first_not_of(" \n") == std::string::npos;
      },
      45))
      << "job array " << job << " did not finish\n"
      << logs(T / "work") << logs(T / "log");
  for (int i = 0; i < 3; ++i)
    ASSERT_TRUE(fs::exists(t + "/sharded/.batch/shard-" + std::to_string(i) + "-of-3.json"))
        << "shard " << i << " wrote no results\n"
        << logs(T / "work");
  const auto merged = test::runCli("batch --merge '" + t + "/sharded'");
  EXPECT_EQ(merged.exitCode, 1) << "the broken take failed\n" << merged.output;
  const auto single = test::runCli("batch" + args + " --out '" + t + "/single' --quiet");
  EXPECT_EQ(single.exitCode, 1) << single.output;

  // The same rows but for the times, and the same outputs.
  auto dropTimes = [](const std::string& csv) {
    std::string out;
    for (const std::string& line : core::splitFields(csv, '\n')) {
      std::vector<std::string> f = core::splitFields(line, ',');
      if (f.size() < 12) continue;
      f[8] = f[9] = "";  // retarget_seconds, seconds
      for (const auto& x : f) out += x + ",";
      out += "\n";
    }
    return out;
  };
  const std::string a = test::slurp(t + "/single/summary.csv"), b = test::slurp(t + "/sharded/summary.csv");
  EXPECT_EQ(dropTimes(a), dropTimes(b)) << a << "\n" << b;
  EXPECT_NE(a.find("t1,done,25,independent"), std::string::npos) << a;
  EXPECT_NE(a.find("broken,failed"), std::string::npos) << a;
  for (const char* take : {"t0", "t1", "t2", "t3"})
    for (const char* f : {"labels.csv", "curves.csv", "mesh.pc2"})
      EXPECT_TRUE(test::slurp(t + "/single/" + take + "/" + f) == test::slurp(t + "/sharded/" + take + "/" + f))
          << take << "/" << f;
  // The array's takes are up to date for a local rerun too (the task's --threads is not an input).
  const auto rerun = test::runCli("batch" + args + " --out '" + t + "/sharded'");
  EXPECT_EQ(rerun.exitCode, 1) << rerun.output;
  for (const char* take : {"t0", "t1", "t2", "t3"})
    EXPECT_NE(rerun.output.find(std::string(take) + ": skipped"), std::string::npos) << take << "\n" << rerun.output;
  std::cout << "[ slurm ] cluster up, 3 array tasks, merge: "
            << std::chrono::duration<double>(Clock::now() - tStart).count() << " s\n";
}

}  // namespace
}  // namespace blendmap
