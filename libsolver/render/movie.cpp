#include "libsolver/render/movie.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace gisim::solver::render {
namespace {

namespace fs = std::filesystem;

std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

// Runs ffmpeg with `args` (no shell: paths may hold any character), its output into `log`;
// writes `target` through target + ".tmp" in `format`.
void run_ffmpeg(std::vector<std::string> args, const std::string& target, const std::string& format) {
  const std::string tmp = target + ".tmp", log = target + ".ffmpeg.log";
  args.insert(args.begin(), {"ffmpeg", "-y", "-nostdin", "-loglevel", "error"});
  args.insert(args.end(), {"-f", format, tmp});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, "ffmpeg", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    std::remove(log.c_str());
    throw std::runtime_error(target +
                             ": ffmpeg cannot be started; install it with pipelines/install-deps.sh "
                             "(Debian package ffmpeg)");
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string why = last_line(log);
    std::remove(tmp.c_str());
    throw std::runtime_error(target + ": ffmpeg failed (exit status " + std::to_string(WEXITSTATUS(status)) + ")" +
                             (why.empty() ? "" : ": " + why) + "; its log is " + log);
  }
  std::remove(log.c_str());
  fs::rename(tmp, target);
}

}  // namespace

void encode_movie(const std::string& frame_pattern, int count, double fps, const std::string& mp4,
                  const std::string& gif, int gif_width) {
  if (count < 1) throw std::runtime_error(mp4 + ": no frames to encode");
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  const std::vector<std::string> input = {"-framerate", rate,          "-start_number", "0",
                                          "-i",         frame_pattern, "-frames:v",     std::to_string(count)};
  std::vector<std::string> video = input;
  video.insert(video.end(), {"-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf", "20", "-movflags", "+faststart"});
  run_ffmpeg(video, mp4, "mp4");
  if (gif.empty()) return;
  // One palette for the whole movie, from its own frames: far smaller and cleaner than
  // ffmpeg's default web palette.
  std::vector<std::string> animated = input;
  animated.insert(animated.end(),
                  {"-vf",
                   "scale=" + std::to_string(gif_width) +
                       ":-1:flags=lanczos,split[a][b];[a]palettegen=max_colors=128:stats_mode=diff[p];[b][p]"
                       "paletteuse=dither=bayer:bayer_scale=4:diff_mode=rectangle",
                   "-loop", "0"});
  run_ffmpeg(animated, gif, "gif");
}

}  // namespace gisim::solver::render
