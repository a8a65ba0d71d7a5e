// The "write report" button's background job (viewer_internal.h, docs/viewer.md): `meridian
// report` in a child process, its log read line by line on a thread.
//
// A child process rather than a thread of the viewer: the report makes its own Vulkan device, and
// volk's function pointers are process-wide globals (volkLoadDevice rewrites them), so a second
// device created beside the frame loop would race with it; a child shares nothing with the frame
// loop, and whatever happens in the report cannot take the viewer down.
#include "viewer/viewer_internal.h"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <regex>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace meridian::viewer::detail {

namespace {

// The environment without RenderDoc's layer switch: `view --renderdoc` sets it for the viewer's
// own instance (gfx/renderdoc.cpp), and the report must not run under the capture layer.
std::vector<std::string> childEnvironment() {
    std::vector<std::string> env;
    for (char** e = environ; e && *e; ++e)
        if (std::strncmp(*e, "ENABLE_VULKAN_RENDERDOC_CAPTURE=", 32) != 0) env.emplace_back(*e);
    return env;
}

std::vector<char*> cStrings(std::vector<std::string>& strings) {
    std::vector<char*> out;
    for (std::string& s : strings) out.push_back(s.data());
    out.push_back(nullptr);
    return out;
}

} // namespace

ReportJob::ReportJob(std::vector<std::string> argv) : start_(Clock::now()) {
    if (argv.empty()) fail("view: the report has no command line");
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0)
        fail("view: cannot start the report: pipe: {}", strerror(errno));
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    // The child's stdout and stderr both go to the pipe (dup2 clears close-on-exec).
    posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 2);
    std::vector<std::string> env = childEnvironment();
    std::vector<char*> cargv = cStrings(argv), cenv = cStrings(env);
    const int rc = posix_spawn(&pid_, cargv[0], &actions, nullptr, cargv.data(), cenv.data());
    posix_spawn_file_actions_destroy(&actions);
    close(fds[1]);
    if (rc != 0) {
        close(fds[0]);
        fail("view: cannot start the report ({}): {}", argv[0], strerror(rc));
    }
    thread_ = std::thread([this, fd = fds[0]] { readOutput(fd); });
}

ReportJob::~ReportJob() {
    if (thread_.joinable()) thread_.join();
}

void ReportJob::readOutput(int fd) {
    // "report: step 2 of 5: ..." lines (cmd_report.cpp) say how far it is.
    const std::regex step(R"(step (\d+) of (\d+))");
    std::string pending;
    char buf[4096];
    for (;;) {
        const ssize_t n = read(fd, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        pending.append(buf, size_t(n));
        size_t eol = 0;
        while ((eol = pending.find('\n')) != std::string::npos) {
            std::string line = pending.substr(0, eol);
            pending.erase(0, eol + 1);
            if (line.empty()) continue;
            std::smatch m;
            std::lock_guard<std::mutex> lock(mutex_);
            if (std::regex_search(line, m, step) && std::stoi(m[2]) > 0)
                fraction_ = float(std::stoi(m[1]) - 1) / float(std::stoi(m[2]));
            logInfo("view: report: {}", line); // the terminal sees the child's log too
            lastLine_ = std::move(line);
        }
    }
    close(fd);
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    std::lock_guard<std::mutex> lock(mutex_);
    exitCode_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    seconds_ = std::chrono::duration<double>(Clock::now() - start_).count();
    if (exitCode_ == 0) fraction_ = 1.0f;
}

ReportJob::Progress ReportJob::progress() const {
    std::lock_guard<std::mutex> lock(mutex_);
    Progress p;
    p.running = !exitCode_.has_value();
    p.exitCode = exitCode_.value_or(-1);
    p.fraction = fraction_;
    p.lastLine = lastLine_;
    p.seconds = p.running ? std::chrono::duration<double>(Clock::now() - start_).count() : seconds_;
    return p;
}

void Viewer::writeReport() {
    if (report_) {
        reportMessage_ = "a report is already being written: one at a time";
    } else if (!o_.reportCommand) {
        reportMessage_ = "this viewer cannot write reports";
    } else if (o_.bake.empty()) {
        reportMessage_ = "the bake is in memory only (no --bake file): nothing to report on";
    } else {
        const std::string page =
            std::filesystem::path(o_.bake).replace_extension(".report.html").string();
        try {
            // The weather shown: the --weather argument (a name or a file) or a preset's name.
            const std::string& shown = weatherNames_[size_t(weatherIndex_)];
            const std::string weather = loadWeather(o_.weather).name == shown ? o_.weather : shown;
            report_ = std::make_unique<ReportJob>(o_.reportCommand(o_.bake, weather, page));
            reportPage_ = page;
            reportFrames_ = 0;
            reportMessage_ = fmt::format("writing {} under {} in the background", page, weather);
        } catch (const std::exception& e) {
            reportMessage_ = fmt::format("report failed: {}", e.what());
        }
    }
    logInfo("view: {}", reportMessage_);
}

void Viewer::pollReport() {
    if (!report_) return;
    const ReportJob::Progress p = report_->progress();
    if (p.running) return;
    report_.reset(); // joins the reader, which has finished
    if (p.exitCode == 0) {
        reportMessage_ = fmt::format("wrote {} in {:.1f} s ({} frames presented meanwhile)",
                                     reportPage_, p.seconds, reportFrames_);
        // Rebaked sectors live in memory until saved: the report read the file.
        if (source_->edits() > 0)
            reportMessage_ +=
                fmt::format(" (of the file: {} rebaked sector(s) unsaved)", source_->edits());
    } else {
        reportMessage_ = fmt::format("report failed (exit code {}): {}", p.exitCode, p.lastLine);
    }
    logInfo("view: {}", reportMessage_);
}

void Viewer::lightToolHooks(int frame) {
    pollReport();
    if (report_) ++reportFrames_; // this frame is presented while the report is written
    auto at = std::find(o_.writeReportAt.begin(), o_.writeReportAt.end(), frame);
    if (at != o_.writeReportAt.end()) {
        o_.writeReportAt.erase(at); // once, even if this frame is not presented at once
        writeReport();
    }
}

void Viewer::finishReport() {
    if (!report_) return;
    logInfo("view: waiting for the report to finish ({})", report_->progress().lastLine);
    while (report_) {
        pollReport();
        if (report_) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
}

} // namespace meridian::viewer::detail
