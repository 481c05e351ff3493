#include "video/video_probe.h"

#include <cstring>
#include <functional>

#include "util/error.h"
#include "video/ffmpeg_util.h"

namespace pba {

namespace {

// An opened input with a decoder for its best video stream.
struct Decoder {
  std::string path;
  ff::InputFormatPtr input;
  AVStream* stream = nullptr;
  ff::CodecContextPtr codec;

  explicit Decoder(const std::string& p) : path(p) {
    AVFormatContext* raw = nullptr;
    int err = avformat_open_input(&raw, path.c_str(), nullptr, nullptr);
    if (err < 0) throw InputError("cannot open video '" + path + "': " + ff::error_string(err));
    input.reset(raw);
    err = avformat_find_stream_info(input.get(), nullptr);
    if (err < 0) throw InputError("cannot read video '" + path + "': " + ff::error_string(err));
    const AVCodec* dec = nullptr;
    const int index = av_find_best_stream(input.get(), AVMEDIA_TYPE_VIDEO, -1, -1, &dec, 0);
    if (index < 0 || !dec) throw InputError("'" + path + "' has no decodable video stream");
    stream = input->streams[index];
    codec.reset(avcodec_alloc_context3(dec));
    if (!codec) throw InternalError("cannot allocate a decoder for '" + path + "'");
    check(avcodec_parameters_to_context(codec.get(), stream->codecpar), "copying parameters");
    codec->thread_count = 0;
    check(avcodec_open2(codec.get(), dec, nullptr), "opening the decoder");
  }

  void check(int err, const char* what) const {
    if (err < 0)
      throw InternalError(std::string("video decoder: ") + what + " failed for '" + path +
                          "': " + ff::error_string(err));
  }

  // Calls on_frame for every decoded frame, including those drained at the end.
  void decode_all(const std::function<void(const AVFrame&)>& on_frame) {
    ff::PacketPtr packet(av_packet_alloc());
    ff::FramePtr frame(av_frame_alloc());
    if (!packet || !frame) throw InternalError("out of memory decoding '" + path + "'");
    auto drain = [&] {
      for (;;) {
        const int err = avcodec_receive_frame(codec.get(), frame.get());
        if (err == AVERROR(EAGAIN) || err == AVERROR_EOF) return;
        if (err < 0) throw InputError("corrupt video '" + path + "': " + ff::error_string(err));
        on_frame(*frame);
        av_frame_unref(frame.get());
      }
    };
    for (;;) {
      const int err = av_read_frame(input.get(), packet.get());
      if (err == AVERROR_EOF) break;
      if (err < 0) throw InputError("cannot read video '" + path + "': " + ff::error_string(err));
      if (packet->stream_index == stream->index) {
        const int serr = avcodec_send_packet(codec.get(), packet.get());
        av_packet_unref(packet.get());
        if (serr < 0 && serr != AVERROR(EAGAIN))
          throw InputError("corrupt video '" + path + "': " + ff::error_string(serr));
        drain();
      } else {
        av_packet_unref(packet.get());
      }
    }
    check(avcodec_send_packet(codec.get(), nullptr), "flushing");
    drain();
  }
};

std::string name_or_unknown(const char* s) {
  return s ? s : "unknown";
}

}  // namespace

VideoInfo probe_video(const std::string& path, bool count_frames) {
  Decoder d(path);
  VideoInfo info;
  const AVCodecParameters* par = d.stream->codecpar;
  info.width = par->width;
  info.height = par->height;
  info.codec = avcodec_get_name(par->codec_id);
  info.pixel_format = name_or_unknown(av_get_pix_fmt_name(static_cast<AVPixelFormat>(par->format)));
  info.color_space = name_or_unknown(av_color_space_name(par->color_space));
  // MP4 stores the stream duration; Matroska only the container's (in ms).
  if (d.stream->duration != AV_NOPTS_VALUE && d.stream->duration > 0)
    info.duration_s = static_cast<double>(d.stream->duration) * av_q2d(d.stream->time_base);
  else if (d.input->duration != AV_NOPTS_VALUE)
    info.duration_s = static_cast<double>(d.input->duration) / AV_TIME_BASE;
  info.fps = av_q2d(d.stream->avg_frame_rate);
  if (count_frames)
    d.decode_all([&](const AVFrame&) { ++info.frames; });
  else
    info.frames = -1;
  return info;
}

std::vector<Image> decode_video_frames(const std::string& path) {
  std::vector<Image> frames;
  for_each_video_frame(path, [&](Image& img) { frames.push_back(std::move(img)); });
  return frames;
}

void for_each_video_frame(const std::string& path, const std::function<void(Image&)>& on_frame) {
  Decoder d(path);
  ff::SwsPtr sws;
  int sws_w = 0, sws_h = 0, sws_fmt = -1;
  d.decode_all([&](const AVFrame& f) {
    if (!sws || f.width != sws_w || f.height != sws_h || f.format != sws_fmt) {
      const auto fmt = static_cast<AVPixelFormat>(f.format);
      sws.reset(sws_getContext(f.width, f.height, fmt, f.width, f.height, AV_PIX_FMT_RGBA,
                               SWS_BICUBIC | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT, nullptr,
                               nullptr, nullptr));
      if (!sws) throw InternalError("cannot convert '" + path + "' frames to RGBA");
      const AVPixFmtDescriptor* desc = av_pix_fmt_desc_get(fmt);
      if (desc && !(desc->flags & AV_PIX_FMT_FLAG_RGB)) {
        // Invert the matrix the stream is tagged with, into full-range RGB.
        int cs = SWS_CS_DEFAULT;
        if (f.colorspace == AVCOL_SPC_BT709)
          cs = SWS_CS_ITU709;
        else if (f.colorspace == AVCOL_SPC_BT2020_NCL || f.colorspace == AVCOL_SPC_BT2020_CL)
          cs = SWS_CS_BT2020;
        const int* coeffs = sws_getCoefficients(cs);
        int* inv_table = nullptr;
        int* table = nullptr;
        int src_range = 0, dst_range = 0, brightness = 0, contrast = 0, saturation = 0;
        sws_getColorspaceDetails(sws.get(), &inv_table, &src_range, &table, &dst_range, &brightness,
                                 &contrast, &saturation);
        sws_setColorspaceDetails(sws.get(), coeffs, f.color_range == AVCOL_RANGE_JPEG ? 1 : 0,
                                 coeffs, 1, brightness, contrast, saturation);
      }
      sws_w = f.width;
      sws_h = f.height;
      sws_fmt = f.format;
    }
    Image img(f.width, f.height);
    uint8_t* dst[4] = {img.rgba.data(), nullptr, nullptr, nullptr};
    const int stride[4] = {f.width * 4, 0, 0, 0};
    sws_scale(sws.get(), f.data, f.linesize, 0, f.height, dst, stride);
    // Packed "X" bytes (bgr0) may be copied into alpha; frames without alpha are opaque.
    const AVPixFmtDescriptor* desc = av_pix_fmt_desc_get(static_cast<AVPixelFormat>(f.format));
    if (!desc || !(desc->flags & AV_PIX_FMT_FLAG_ALPHA))
      for (size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;
    on_frame(img);
  });
}

std::vector<std::string> available_encoders() {
  std::vector<std::string> names;
  if (avcodec_find_encoder_by_name("libx264")) names.push_back("h264");
  if (avcodec_find_encoder_by_name("ffv1")) names.push_back("ffv1");
  return names;
}

}  // namespace pba
