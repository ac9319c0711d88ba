#pragma once
// A run's frames as a movie: numbered PNGs encoded by ffmpeg (Debian package ffmpeg) into an
// MP4 for slides and a small animated GIF for a README.
#include <string>

namespace gisim::solver::render {

/// Encodes the PNGs `frame_pattern` (printf-style "%06d", numbered from 0, `count` of them, one
/// size) at `fps` frames per second into `mp4` (H.264, yuv420p, CRF 20) and, unless `gif` is
/// empty, into `gif` (`gif_width` pixels wide, aspect kept, a 128-colour palette made from the
/// frames themselves). Each file is written under a temporary name and renamed. Throws
/// std::runtime_error naming the file and ffmpeg's last message when encoding fails, or the fix
/// when ffmpeg is not installed.
void encode_movie(const std::string& frame_pattern, int count, double fps, const std::string& mp4,
                  const std::string& gif, int gif_width);

}  // namespace gisim::solver::render
