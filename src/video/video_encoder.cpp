#include "video/video_encoder.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>
#include <optional>
#include <utility>

#include "util/error.h"
#include "util/render_limits.h"
#include "video/atomic_file.h"
#include "video/ffmpeg_util.h"

namespace pba {

namespace {

// What each codec name of VideoSettings means; the one place these choices are made.
struct CodecChoice {
  const char* name;
  const char* encoder;    // libavcodec encoder
  const char* muxer;      // given explicitly: the temporary name has no usable extension
  const char* extension;  // required extension of the final path
  AVPixelFormat pix_fmt;
};

constexpr std::array<CodecChoice, 2> kCodecs = {{
    {"h264", "libx264", "mp4", ".mp4", AV_PIX_FMT_YUV420P},
    // bgr0 holds 8-bit RGB exactly; FFV1 is intra-only and lossless, and MP4 cannot carry it.
    {"ffv1", "ffv1", "matroska", ".mkv", AV_PIX_FMT_BGR0},
}};

constexpr std::array<const char*, 10> kX264Presets = {
    "ultrafast", "superfast", "veryfast", "faster",   "fast",
    "medium",    "slow",      "slower",   "veryslow", "placebo"};

std::string allowed_codecs() {
  std::string s;
  for (const auto& c : kCodecs) s += (s.empty() ? "" : ", ") + std::string(c.name);
  return s;
}

const CodecChoice& choose_codec(const std::string& name) {
  for (const auto& c : kCodecs)
    if (name == c.name) return c;
  throw InputError("unknown video codec '" + name + "'; allowed: " + allowed_codecs());
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return ext;
}

const CodecChoice& validate_settings(const VideoSettings& s) {
  const CodecChoice& choice = choose_codec(s.codec);
  const std::string size = std::to_string(s.width) + "x" + std::to_string(s.height);
  if (s.width <= 0 || s.height <= 0 || s.width > kMaxImageSize || s.height > kMaxImageSize)
    throw InputError("video size " + size + " is out of range (1.." +
                     std::to_string(kMaxImageSize) + ")");
  if (choice.pix_fmt == AV_PIX_FMT_YUV420P && (s.width % 2 != 0 || s.height % 2 != 0))
    throw InputError(std::string(choice.name) +
                     " video (yuv420p) needs an even width and height, got " + size);
  if (s.fps <= 0 || s.fps > 1000)
    throw InputError("video fps " + std::to_string(s.fps) + " is out of range (1..1000)");
  if (s.threads < 0) throw InputError("video threads must be >= 0 (0 = auto)");
  if (choice.pix_fmt == AV_PIX_FMT_YUV420P) {
    if (s.crf < 0 || s.crf > 51)
      throw InputError("video crf " + std::to_string(s.crf) + " is out of range (0..51)");
    if (std::find_if(kX264Presets.begin(), kX264Presets.end(),
                     [&](const char* p) { return s.preset == p; }) == kX264Presets.end()) {
      std::string list;
      for (const char* p : kX264Presets) list += (list.empty() ? "" : ", ") + std::string(p);
      throw InputError("unknown x264 preset '" + s.preset + "'; allowed: " + list);
    }
  }
  if (lower_extension(s.path) != choice.extension)
    throw InputError("'" + s.path + "': " + choice.name + " video must be written to a " +
                     choice.extension + " file");
  return choice;
}

const CodecChoice& validate(const VideoSettings& s) {
  const CodecChoice& choice = validate_settings(s);
  check_output_directory(s.path);
  return choice;
}

}  // namespace

void validate_video_settings(const VideoSettings& s) {
  validate_settings(s);
}

struct VideoEncoder::Impl {
  VideoSettings settings;
  const CodecChoice* choice = nullptr;
  // Declared before the muxer, so it is removed after the muxer closed it, also when the
  // constructor throws after the file was opened (a full disk at write_header).
  std::optional<TemporaryFile> temp;
  std::string temp_path;
  bool finished = false;
  int frames = 0;

  // release() frees these codec first, muxer (and with it the file) last.
  ff::OutputFormatPtr muxer;
  AVStream* stream = nullptr;  // owned by muxer
  ff::CodecContextPtr codec;
  ff::FramePtr frame;
  ff::PacketPtr packet;
  ff::SwsPtr sws;  // RGBA -> YUV, h264 only

  explicit Impl(const VideoSettings& s);
  ~Impl();
  void check(int err, const char* what) const;
  void open_codec(const AVCodec* enc);
  void open_file();
  void convert(const Image& img);
  void send(const AVFrame* f);  // nullptr flushes
  void release() noexcept;
};

void VideoEncoder::Impl::check(int err, const char* what) const {
  if (err < 0)
    throw InternalError(std::string("video encoder: ") + what + " failed for '" + temp_path +
                        "': " + ff::error_string(err));
}

VideoEncoder::Impl::Impl(const VideoSettings& s) : settings(s) {
  choice = &validate(s);
  temp_path = temporary_path_for(s.path);

  const AVCodec* enc = avcodec_find_encoder_by_name(choice->encoder);
  if (!enc)
    throw InputError(std::string("video codec '") + choice->name + "' is unavailable: encoder '" +
                     choice->encoder + "' is missing from this FFmpeg build");

  AVFormatContext* raw = nullptr;
  check(avformat_alloc_output_context2(&raw, nullptr, choice->muxer, temp_path.c_str()),
        "allocating the muxer");
  muxer.reset(raw);
  // Bit-exact output: no random Matroska UIDs, no library version strings.
  muxer->flags |= AVFMT_FLAG_BITEXACT;
  stream = avformat_new_stream(muxer.get(), nullptr);
  if (!stream) check(AVERROR(ENOMEM), "creating the stream");

  open_codec(enc);
  open_file();

  frame.reset(av_frame_alloc());
  packet.reset(av_packet_alloc());
  if (!frame || !packet) check(AVERROR(ENOMEM), "allocating frame/packet");
  frame->format = choice->pix_fmt;
  frame->width = s.width;
  frame->height = s.height;
  check(av_frame_get_buffer(frame.get(), 0), "allocating the frame buffer");

  if (choice->pix_fmt == AV_PIX_FMT_YUV420P) {
    sws.reset(sws_getContext(
        s.width, s.height, AV_PIX_FMT_RGBA, s.width, s.height, AV_PIX_FMT_YUV420P,
        SWS_BICUBIC | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INP, nullptr, nullptr, nullptr));
    if (!sws) check(AVERROR(EINVAL), "creating the RGBA->YUV converter");
    // swscale defaults to BT.601; the stream is tagged BT.709, so convert with that matrix,
    // from full-range RGB to limited-range YUV.
    int* inv_table = nullptr;
    int* table = nullptr;
    int src_range = 0, dst_range = 0, brightness = 0, contrast = 0, saturation = 0;
    sws_getColorspaceDetails(sws.get(), &inv_table, &src_range, &table, &dst_range, &brightness,
                             &contrast, &saturation);
    const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
    check(sws_setColorspaceDetails(sws.get(), bt709, 1, bt709, 0, brightness, contrast, saturation),
          "setting the BT.709 matrix");
  }
}

void VideoEncoder::Impl::open_codec(const AVCodec* enc) {
  codec.reset(avcodec_alloc_context3(enc));
  if (!codec) check(AVERROR(ENOMEM), "allocating the codec context");
  AVCodecContext* c = codec.get();
  c->width = settings.width;
  c->height = settings.height;
  c->pix_fmt = choice->pix_fmt;
  c->time_base = AVRational{1, settings.fps};
  c->framerate = AVRational{settings.fps, 1};
  c->sample_aspect_ratio = AVRational{1, 1};
  c->thread_count = settings.threads;
  if (choice->pix_fmt == AV_PIX_FMT_YUV420P) {
    c->color_primaries = AVCOL_PRI_BT709;
    c->color_trc = AVCOL_TRC_BT709;
    c->colorspace = AVCOL_SPC_BT709;
    c->color_range = AVCOL_RANGE_MPEG;
  } else {  // the RGB frames are sRGB
    c->color_primaries = AVCOL_PRI_BT709;
    c->color_trc = AVCOL_TRC_IEC61966_2_1;
    c->colorspace = AVCOL_SPC_RGB;
    c->color_range = AVCOL_RANGE_JPEG;
  }
  if (muxer->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  c->flags |= AV_CODEC_FLAG_BITEXACT;

  AVDictionary* opts = nullptr;
  if (choice->pix_fmt == AV_PIX_FMT_YUV420P) {
    av_dict_set(&opts, "crf", std::to_string(settings.crf).c_str(), 0);
    av_dict_set(&opts, "preset", settings.preset.c_str(), 0);
  } else {
    av_dict_set(&opts, "level", "3", 0);  // version 3: slices (threads) and per-slice CRCs
  }
  const int err = avcodec_open2(c, enc, &opts);
  av_dict_free(&opts);
  check(err, "opening the encoder");
  check(avcodec_parameters_from_context(stream->codecpar, c), "copying codec parameters");
  stream->time_base = c->time_base;  // a hint: the muxer may choose another in write_header
  stream->avg_frame_rate = c->framerate;
}

void VideoEncoder::Impl::open_file() {
  temp.emplace(settings.path);
  const int err = avio_open(&muxer->pb, temp_path.c_str(), AVIO_FLAG_WRITE);
  if (err < 0)
    throw_cannot_create(
        "cannot write video '" + settings.path + "' (temporary file '" + temp_path + "')",
        AVUNERROR(err));
  AVDictionary* opts = nullptr;
  // faststart: the muxer moves the index (moov) before the data so players can stream it.
  if (std::string(choice->muxer) == "mp4") av_dict_set(&opts, "movflags", "+faststart", 0);
  const int herr = avformat_write_header(muxer.get(), &opts);
  av_dict_free(&opts);
  check(herr, "writing the header");
}

void VideoEncoder::Impl::convert(const Image& img) {
  if (sws) {
    const uint8_t* src[4] = {img.rgba.data(), nullptr, nullptr, nullptr};
    const int stride[4] = {img.width * 4, 0, 0, 0};
    sws_scale(sws.get(), src, stride, 0, img.height, frame->data, frame->linesize);
    return;
  }
  // RGBA -> bgr0 is a byte shuffle; done by hand so it is exact by construction.
  for (int y = 0; y < img.height; ++y) {
    const uint8_t* s = img.pixel(0, y);
    uint8_t* d = frame->data[0] + static_cast<ptrdiff_t>(y) * frame->linesize[0];
    for (int x = 0; x < img.width; ++x, s += 4, d += 4) {
      d[0] = s[2];
      d[1] = s[1];
      d[2] = s[0];
      d[3] = 255;
    }
  }
}

void VideoEncoder::Impl::send(const AVFrame* f) {
  check(avcodec_send_frame(codec.get(), f), "sending a frame");
  for (;;) {
    const int err = avcodec_receive_packet(codec.get(), packet.get());
    if (err == AVERROR(EAGAIN) || err == AVERROR_EOF) return;
    check(err, "receiving a packet");
    // Every frame lasts one tick of 1/fps; without this the last frame has no duration and
    // N frames would not last N/fps seconds.
    packet->duration = 1;
    av_packet_rescale_ts(packet.get(), codec->time_base, stream->time_base);
    packet->stream_index = stream->index;
    check(av_interleaved_write_frame(muxer.get(), packet.get()), "writing a packet");
  }
}

void VideoEncoder::Impl::release() noexcept {
  sws.reset();
  packet.reset();
  frame.reset();
  codec.reset();
  muxer.reset();  // closes the file
  stream = nullptr;
}

VideoEncoder::Impl::~Impl() {
  release();  // closes the file before `temp` removes it
}

VideoEncoder::VideoEncoder(const VideoSettings& settings)
    : impl_(std::make_unique<Impl>(settings)) {}
VideoEncoder::~VideoEncoder() = default;
VideoEncoder::VideoEncoder(VideoEncoder&&) noexcept = default;
VideoEncoder& VideoEncoder::operator=(VideoEncoder&&) noexcept = default;

void VideoEncoder::write(const Image& img) {
  if (!impl_) throw InternalError("VideoEncoder::write on a moved-from encoder");
  Impl& m = *impl_;
  if (m.finished || !m.codec) throw InternalError("VideoEncoder::write after finish()");
  if (img.width != m.settings.width || img.height != m.settings.height ||
      img.rgba.size() != static_cast<size_t>(img.width) * img.height * 4)
    throw InputError("video frame is " + std::to_string(img.width) + "x" +
                     std::to_string(img.height) + ", the video '" + m.settings.path + "' is " +
                     std::to_string(m.settings.width) + "x" + std::to_string(m.settings.height));
  // The encoder may still reference the previous buffer.
  m.check(av_frame_make_writable(m.frame.get()), "making the frame writable");
  m.convert(img);
  m.frame->pts = m.frames;  // in codec time_base 1/fps
  m.send(m.frame.get());
  ++m.frames;
}

void VideoEncoder::finish() {
  if (!impl_) throw InternalError("VideoEncoder::finish on a moved-from encoder");
  Impl& m = *impl_;
  if (m.finished || !m.codec) throw InternalError("VideoEncoder::finish called twice");
  m.send(nullptr);
  m.check(av_write_trailer(m.muxer.get()), "writing the trailer");
  m.check(avio_closep(&m.muxer->pb), "closing the file");
  m.release();
  m.temp->commit();
  m.finished = true;
}

const std::string& VideoEncoder::temporary_path() const {
  return impl_->temp_path;
}
int VideoEncoder::frames_written() const {
  return impl_->frames;
}

}  // namespace pba
