// One writer at a time (docs/baker.md): `bake --out X` and `bake --update X` lock X.lock; a
// second writer waits or fails naming the holder; two parallel updates both land; a dead
// writer's temporary file is removed by the next writer.
#include "probes/bakefile.h"
#include "core/file.h"
#include "support/cli.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

namespace meridian::test {
namespace {

namespace fs = std::filesystem;

// A small quick bake (80 m town, coarse capture): a few seconds per bake or update.
const std::string kBake = "bake --scene town --size 80 --seed 3 --spacing 4 --face-resolution 6 "
                          "--times 6,12,18 --threads 2 ";

TEST(BakeLock, ASecondWriterWaitsOrFailsNamingTheHolder) {
    const fs::path dir = testOutDir("bake_lock");
    const fs::path out = dir / "b.mbake";
    // This test process plays the first writer: it holds the lock and records its pid (close on
    // exec: the commands it starts must not inherit the lock).
    const int fd = ::open((out.string() + ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
    const std::string pid = std::to_string(::getpid()) + "\n";
    ASSERT_EQ(::write(fd, pid.data(), pid.size()), ssize_t(pid.size()));
    CommandResult r = runMeridian(kBake + "--lock-wait 0 --out " + out.string());
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(
        r.output.find(out.string() + " is being written by pid " + std::to_string(::getpid())),
        std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(out));
    // Waiting: the holder lets go after a second, and the waiting bake then writes the file.
    const std::string wait = kBake + "--lock-wait 60 --out " + out.string() + " > " +
                             (dir / "wait.log").string() + " 2>&1";
    FILE* waiting = popen((meridianBin() + " " + wait).c_str(), "r");
    ASSERT_NE(waiting, nullptr);
    ::sleep(1);
    EXPECT_FALSE(fs::exists(out)); // still waiting: nothing written
    ::close(fd);                   // releases the lock
    const int status = pclose(waiting);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << readTextFile(dir / "wait.log");
    EXPECT_NE(readTextFile(dir / "wait.log").find("waiting for it"), std::string::npos)
        << readTextFile(dir / "wait.log");
    EXPECT_NO_THROW(probes::readBake(out));
}

TEST(BakeLock, StaleTemporariesOfDeadWritersAreRemoved) {
    const fs::path dir = testOutDir("bake_lock_stale");
    const fs::path out = dir / "b.mbake";
    // A dead writer's pid: a child that has exited and been reaped.
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    ASSERT_GT(child, 0);
    ::waitpid(child, nullptr, 0);
    const fs::path stale = out.string() + ".tmp." + std::to_string(child);
    const fs::path live = out.string() + ".tmp." + std::to_string(::getpid());
    std::ofstream(stale) << "half a bake";
    std::ofstream(live) << "someone else's";
    const CommandResult r = runMeridian(kBake + "--out " + out.string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_FALSE(fs::exists(stale)) << r.output;
    EXPECT_TRUE(fs::exists(live)); // a running process's file is not touched
    EXPECT_NE(r.output.find("writer that died"), std::string::npos) << r.output;
}

// The probes of the columns whose centre lies in [x0, x1] x [y0, y1]: state, height and texels.
struct RegionProbes {
    std::vector<uint8_t> bytes;
    size_t baked = 0;
};
RegionProbes probesIn(const probes::Bake& b, float x0, float y0, float x1, float y1) {
    RegionProbes out;
    const uint32_t n = b.settings.sectorProbes;
    const uint32_t times = uint32_t(b.settings.times.size());
    for (const probes::Sector& s : b.sectors)
        for (uint32_t v = 0; v < n; ++v)
            for (uint32_t u = 0; u < n; ++u) {
                const ivec2 c(s.index.x * int(n) + int(u), s.index.y * int(n) + int(v));
                const vec3 p = probes::columnPosition(b, c, 0.0f);
                if (p.x < x0 || p.x > x1 || p.y < y0 || p.y > y1) continue;
                const probes::ProbeInfo& info = s.probes[v * n + u];
                out.baked += info.state != probes::ProbeState::Empty;
                out.bytes.push_back(uint8_t(info.state));
                for (uint32_t t = 0; t < times; ++t)
                    for (uint32_t ch = 0; ch < 3; ++ch)
                        for (int k = 0; k < 4; ++k)
                            out.bytes.push_back(
                                s.texture[probes::sectorTexelOffset(n, u, v, ch, t) + size_t(k)]);
            }
    return out;
}

TEST(BakeLock, TwoParallelUpdatesOfDifferentRegionsBothLand) {
    const fs::path dir = testOutDir("bake_lock_parallel");
    const fs::path full = dir / "full.mbake";
    ASSERT_EQ(runMeridian(kBake + "--out " + full.string()).exitCode, 0);
    const probes::Bake reference = probes::readBake(full);
    // A copy whose two regions are damaged (texels zeroed): each update must restore its region
    // to the reference.
    const float r[2][4] = {{-36, -36, -4, 36}, {4, -36, 36, 36}};
    const fs::path x = dir / "x.mbake";
    {
        probes::Bake damaged = reference;
        const uint32_t n = damaged.settings.sectorProbes;
        for (probes::Sector& s : damaged.sectors)
            for (uint32_t v = 0; v < n; ++v)
                for (uint32_t u = 0; u < n; ++u) {
                    const ivec2 c(s.index.x * int(n) + int(u), s.index.y * int(n) + int(v));
                    const vec3 p = probes::columnPosition(damaged, c, 0.0f);
                    for (const auto& q : r)
                        if (p.x >= q[0] && p.x <= q[2] && p.y >= q[1] && p.y <= q[3])
                            for (uint32_t t = 0; t < damaged.settings.times.size(); ++t)
                                for (uint32_t ch = 0; ch < 3; ++ch)
                                    for (int k = 0; k < 4; ++k)
                                        s.texture[probes::sectorTexelOffset(n, u, v, ch, t) +
                                                  size_t(k)] = 0;
                }
        writeFileAtomic(x, probes::serializeBake(damaged));
    }
    for (const auto& q : r) {
        const RegionProbes before = probesIn(probes::readBake(x), q[0], q[1], q[2], q[3]);
        ASSERT_GT(probesIn(reference, q[0], q[1], q[2], q[3]).baked, 0u);
        ASSERT_NE(before.bytes, probesIn(reference, q[0], q[1], q[2], q[3]).bytes);
    }
    // Both at once; each reads the file, rebakes for seconds and writes it back. Without the
    // lock the second to finish wrote over the first one's region.
    std::string script;
    for (int i = 0; i < 2; ++i)
        script += fmt::format("({} {} --update {} --region={},{},{},{} > {} 2>&1; echo $? > {}) & ",
                              meridianBin(), kBake, x.string(), r[i][0], r[i][1], r[i][2], r[i][3],
                              (dir / fmt::format("u{}.log", i)).string(),
                              (dir / fmt::format("u{}.rc", i)).string());
    ASSERT_EQ(std::system(("bash -c '" + script + "wait'").c_str()), 0);
    for (int i = 0; i < 2; ++i)
        EXPECT_EQ(readTextFile(dir / fmt::format("u{}.rc", i)), "0\n")
            << readTextFile(dir / fmt::format("u{}.log", i));
    const probes::Bake updated = probes::readBake(x);
    for (const auto& q : r)
        EXPECT_EQ(probesIn(updated, q[0], q[1], q[2], q[3]).bytes,
                  probesIn(reference, q[0], q[1], q[2], q[3]).bytes)
            << "region " << q[0] << "," << q[1] << "," << q[2] << "," << q[3] << " was lost";
}

} // namespace
} // namespace meridian::test
