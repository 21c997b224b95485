#include "lightpaint/io/video.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <algorithm>
#include <cctype>
#include <cstring>
#include <memory>
#include <string>

#include "file_names.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/io/atomic_file.hpp"

namespace lightpaint {
namespace {

namespace fs = std::filesystem;

std::string av_message(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

struct FormatCloser {
  void operator()(AVFormatContext* f) const {
    if (f != nullptr && !(f->oformat->flags & AVFMT_NOFILE) && f->pb != nullptr)
      avio_closep(&f->pb);
    avformat_free_context(f);
  }
};
struct CodecCloser {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct FrameCloser {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketCloser {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct ScaleCloser {
  void operator()(SwsContext* s) const { sws_freeContext(s); }
};

// One open encoder writing into one file.
class Encoder {
 public:
  Encoder(const fs::path& tmp, const fs::path& shown, const VideoOptions& o)
      : shown_(shown), width_(o.width), height_(o.height) {
    const bool mjpeg = lower_extension(shown) == ".avi";
    AVFormatContext* f = nullptr;
    check(avformat_alloc_output_context2(&f, nullptr, nullptr, tmp.c_str()), "choose a container");
    format_.reset(f);
    const AVCodec* codec = mjpeg ? avcodec_find_encoder(AV_CODEC_ID_MJPEG)
                                 : avcodec_find_encoder_by_name(o.h264_encoder.c_str());
    if (codec == nullptr && !mjpeg) {
      codec = avcodec_find_encoder(AV_CODEC_ID_MPEG4);
      if (codec != nullptr)
        note_ = "this machine's FFmpeg has no H.264 encoder '" + o.h264_encoder +
                "' (libavcodec built without libx264?): wrote MPEG-4 Part 2 instead, which "
                "desktops play but an iPad may not at the display's size; install FFmpeg with "
                "libx264 (Debian's libavcodec has it) for H.264, or write PNG frames (--out DIR)";
    }
    if (codec == nullptr)
      throw Error(std::string("this machine's FFmpeg has no ") + (mjpeg ? "Motion JPEG" : "H.264") +
                  " encoder (libavcodec built without libx264?): write PNG frames into a folder "
                  "instead (--out DIR)");
    const bool h264 = !mjpeg && note_.empty();
    codec_.reset(avcodec_alloc_context3(codec));
    AVCodecContext* c = codec_.get();
    c->width = (o.width + 1) / 2 * 2;  // 4:2:0 needs an even size
    c->height = (o.height + 1) / 2 * 2;
    c->time_base = av_inv_q(av_d2q(o.fps, 100000));
    c->framerate = av_d2q(o.fps, 100000);
    c->pix_fmt = mjpeg ? AV_PIX_FMT_YUVJ420P : AV_PIX_FMT_YUV420P;
    c->color_range = mjpeg ? AVCOL_RANGE_JPEG : AVCOL_RANGE_MPEG;
    c->colorspace = AVCOL_SPC_BT709;
    c->color_primaries = AVCOL_PRI_BT709;
    c->color_trc = AVCOL_TRC_BT709;
    c->gop_size = static_cast<int>(std::clamp(o.fps, 1.0, 600.0));  // a keyframe a second
    if (format_->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    AVDictionary* opts = nullptr;
    if (mjpeg) {
      c->flags |= AV_CODEC_FLAG_QSCALE;
      c->global_quality = FF_QP2LAMBDA * 2;
    } else if (h264) {
      c->profile = FF_PROFILE_H264_HIGH;
      av_dict_set(&opts, "preset", "veryfast", 0);
      av_dict_set(&opts, "crf", std::to_string(std::clamp(o.crf, 0, 51)).c_str(), 0);
    } else {  // MPEG-4 Part 2: a fixed quantiser near H.264's crf 18 in look
      c->flags |= AV_CODEC_FLAG_QSCALE;
      c->global_quality = FF_QP2LAMBDA * 3;
    }
    const int opened = avcodec_open2(c, codec, &opts);
    av_dict_free(&opts);
    check(opened, "open the encoder");
    stream_ = avformat_new_stream(format_.get(), nullptr);
    if (stream_ == nullptr) throw Error("cannot write the video '" + shown_.string() + "'");
    stream_->time_base = c->time_base;
    stream_->avg_frame_rate = c->framerate;
    check(avcodec_parameters_from_context(stream_->codecpar, c), "describe the stream");
    check(avio_open(&format_->pb, tmp.c_str(), AVIO_FLAG_WRITE), "create the file");
    AVDictionary* mux = nullptr;
    av_dict_set(&mux, "movflags", "+faststart", 0);  // playable while it downloads (MP4, MOV)
    const int header = avformat_write_header(format_.get(), &mux);
    av_dict_free(&mux);
    check(header, "write the header");

    // Motion JPEG's yuvj420p is yuv420p in full range: converted as that (swscale warns that the
    // j formats are deprecated), the range set below.
    const AVPixelFormat planes = mjpeg ? AV_PIX_FMT_YUV420P : c->pix_fmt;
    scale_.reset(sws_getContext(width_, height_, AV_PIX_FMT_RGBA, width_, height_, planes,
                                SWS_POINT, nullptr, nullptr, nullptr));
    if (scale_ == nullptr) throw Error("cannot convert frames for '" + shown_.string() + "'");
    const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
    sws_setColorspaceDetails(scale_.get(), bt709, 1, bt709, mjpeg ? 1 : 0, 0, 1 << 16, 1 << 16);
    frame_.reset(av_frame_alloc());
    frame_->format = c->pix_fmt;
    frame_->width = c->width;
    frame_->height = c->height;
    check(av_frame_get_buffer(frame_.get(), 0), "allocate a frame");
    packet_.reset(av_packet_alloc());
  }

  void add(const Image& img) {
    if (img.width != width_ || img.height != height_)
      throw InputError("a frame of " + std::to_string(img.width) + " x " +
                       std::to_string(img.height) + " pixels for a video of " +
                       std::to_string(width_) + " x " + std::to_string(height_));
    check(av_frame_make_writable(frame_.get()), "reuse a frame");
    clear_padding();
    const std::uint8_t* src[1] = {img.rgba.data()};
    const int stride[1] = {4 * img.width};
    sws_scale(scale_.get(), src, stride, 0, height_, frame_->data, frame_->linesize);
    frame_->pts = next_pts_++;
    send(frame_.get());
  }

  const std::string& note() const { return note_; }

  void finish() {
    send(nullptr);
    check(av_write_trailer(format_.get()), "finish the file");
    check(avio_closep(&format_->pb), "close the file");
  }

 private:
  void check(int code, const char* what) const {
    if (code < 0)
      throw Error("cannot write the video '" + shown_.string() + "': could not " + what + " (" +
                  av_message(code) + ")");
  }

  // The extra column and row of an odd-sized video, black.
  void clear_padding() {
    const AVCodecContext* c = codec_.get();
    if (c->width == width_ && c->height == height_) return;  // an even size has none
    const bool full = c->color_range == AVCOL_RANGE_JPEG;
    for (int plane = 0; plane < 3; ++plane) {
      const int w = plane == 0 ? c->width : c->width / 2,
                h = plane == 0 ? c->height : c->height / 2;
      const int used_w = plane == 0 ? width_ : (width_ + 1) / 2;
      const int used_h = plane == 0 ? height_ : (height_ + 1) / 2;
      const std::uint8_t black = plane == 0 ? (full ? 0 : 16) : 128;
      for (int y = 0; y < h; ++y) {
        std::uint8_t* row =
            frame_->data[plane] + static_cast<std::ptrdiff_t>(y) * frame_->linesize[plane];
        if (y >= used_h)
          std::memset(row, black, static_cast<std::size_t>(w));
        else if (used_w < w)
          std::memset(row + used_w, black, static_cast<std::size_t>(w - used_w));
      }
    }
  }

  void send(AVFrame* f) {
    check(avcodec_send_frame(codec_.get(), f), "encode a frame");
    for (;;) {
      const int r = avcodec_receive_packet(codec_.get(), packet_.get());
      if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
      check(r, "encode a frame");
      av_packet_rescale_ts(packet_.get(), codec_->time_base, stream_->time_base);
      packet_->stream_index = stream_->index;
      check(av_interleaved_write_frame(format_.get(), packet_.get()), "write a frame");
    }
  }

  fs::path shown_;
  int width_, height_;
  std::int64_t next_pts_ = 0;
  std::unique_ptr<AVFormatContext, FormatCloser> format_;
  std::string note_;
  std::unique_ptr<AVCodecContext, CodecCloser> codec_;
  AVStream* stream_ = nullptr;
  std::unique_ptr<SwsContext, ScaleCloser> scale_;
  std::unique_ptr<AVFrame, FrameCloser> frame_;
  std::unique_ptr<AVPacket, PacketCloser> packet_;
};

}  // namespace

std::string write_video(const fs::path& path, const VideoOptions& options, std::size_t count,
                        const std::function<Image(std::size_t)>& frame,
                        const std::function<void(std::size_t)>& progress) {
  if (!is_video_file(path))
    throw InputError("cannot write the video '" + path.string() +
                     "': name it .mp4, .mov or .mkv (H.264), or .avi (Motion JPEG)");
  if (options.width <= 0 || options.height <= 0 || options.width > 8192 || options.height > 8192)
    throw InputError("a video is 1 to 8192 pixels wide and high, not " +
                     std::to_string(options.width) + " x " + std::to_string(options.height));
  if (!(options.fps >= 1 && options.fps <= 1000))
    throw InputError("a video's frame rate is 1 to 1000 per second");
  if (count == 0) throw InputError("a video needs at least one frame");
  // libx264 reports its settings at FFmpeg's default level (info) on stderr; quieter, unless the
  // program chose a level of its own.
  if (av_log_get_level() == AV_LOG_INFO) av_log_set_level(AV_LOG_WARNING);
  std::string note;
  write_atomically(path, [&](const fs::path& tmp) {
    Encoder encoder(tmp, path, options);
    for (std::size_t i = 0; i < count; ++i) {
      encoder.add(frame(i));
      if (progress) progress(i + 1);
    }
    encoder.finish();
    note = encoder.note();
  });
  return note;
}

}  // namespace lightpaint
