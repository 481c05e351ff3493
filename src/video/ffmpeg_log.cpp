#include "video/ffmpeg_log.h"

extern "C" {
#include <libavutil/log.h>
}

namespace pba {
void quiet_ffmpeg_log() {
  av_log_set_level(AV_LOG_ERROR);
}
}  // namespace pba
