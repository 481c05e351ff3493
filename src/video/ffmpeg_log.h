// FFmpeg's log level is process-wide state: the command line sets it once at start-up so x264's
// statistics do not clutter the terminal; errors still print.
#pragma once

namespace pba {
void quiet_ffmpeg_log();
}  // namespace pba
