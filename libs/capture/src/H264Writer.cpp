#include "H264Writer.h"

#include <string>

#include "arlight/core/Error.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

namespace arlight::capture {

namespace {

std::string avError(int code) {
    char text[AV_ERROR_MAX_STRING_SIZE] = {};
    av_strerror(code, text, sizeof text);
    return text;
}

}  // namespace

struct H264Writer::Impl {
    std::string name;
    AVFormatContext* format = nullptr;
    AVCodecContext* codec = nullptr;
    AVStream* stream = nullptr;
    AVFrame* frame = nullptr;
    AVPacket* packet = nullptr;
    SwsContext* scale = nullptr;
    int width = 0, height = 0;
    std::int64_t next = 0;
    bool finished = false;

    void check(int code, const char* what) const {
        if (code < 0) fail(name, std::string(what) + ": " + avError(code));
    }
    // Sends a frame (nullptr: the end) and writes the packets it gives.
    void encode(AVFrame* f) {
        check(avcodec_send_frame(codec, f), "H.264 encoding");
        for (;;) {
            const int r = avcodec_receive_packet(codec, packet);
            if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
            check(r, "H.264 encoding");
            av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
            packet->stream_index = stream->index;
            check(av_interleaved_write_frame(format, packet), "writing the video");
        }
    }
    ~Impl() {
        sws_freeContext(scale);
        av_packet_free(&packet);
        av_frame_free(&frame);
        avcodec_free_context(&codec);
        if (format && format->pb) avio_closep(&format->pb);
        avformat_free_context(format);
    }
};

H264Writer::H264Writer(const std::filesystem::path& file, const std::string& container, int width, int height,
                       double fps, int crf, const std::string& name)
    : mImpl(std::make_unique<Impl>()) {
    Impl& m = *mImpl;
    m.name = name, m.width = width, m.height = height;
    av_log_set_level(AV_LOG_ERROR);  // x264's statistics are not the user's business; errors are reported
    m.check(avformat_alloc_output_context2(&m.format, nullptr, container.c_str(), file.c_str()),
            "the container");
    const AVCodec* h264 = avcodec_find_encoder_by_name("libx264");
    if (!h264) h264 = avcodec_find_encoder(AV_CODEC_ID_H264);
    if (!h264) fail(name, "this FFmpeg has no H.264 encoder (write .avi, or --video-codec mpeg4)");
    m.stream = avformat_new_stream(m.format, nullptr);
    m.codec = avcodec_alloc_context3(h264);
    m.packet = av_packet_alloc();
    m.frame = av_frame_alloc();
    if (!m.stream || !m.codec || !m.packet || !m.frame) fail(name, "out of memory starting the video");
    m.codec->width = width, m.codec->height = height;
    // 4:2:0 (what every player plays) needs an even size; an odd one keeps full chroma.
    m.codec->pix_fmt = width % 2 == 0 && height % 2 == 0 ? AV_PIX_FMT_YUV420P : AV_PIX_FMT_YUV444P;
    m.codec->time_base = av_inv_q(av_d2q(fps, 1 << 20));
    m.codec->framerate = av_d2q(fps, 1 << 20);
    // BT.601 limited range, as tagged (what OpenCV's reader and every player assume untagged, too).
    m.codec->colorspace = AVCOL_SPC_SMPTE170M, m.codec->color_primaries = AVCOL_PRI_BT709;
    m.codec->color_trc = AVCOL_TRC_IEC61966_2_1, m.codec->color_range = AVCOL_RANGE_MPEG;
    if (m.format->oformat->flags & AVFMT_GLOBALHEADER) m.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    // No B-frames: presentation order is decoding order, so every reader counts the frames and the rate
    // the container gives (with B-frames, MP4's edit list made OpenCV read 29 of 30 frames at 25.9 fps).
    m.codec->max_b_frames = 0;
    av_opt_set(m.codec->priv_data, "crf", std::to_string(crf).c_str(), 0);
    av_opt_set(m.codec->priv_data, "preset", "medium", 0);
    m.check(avcodec_open2(m.codec, h264, nullptr), "the H.264 encoder");
    m.check(avcodec_parameters_from_context(m.stream->codecpar, m.codec), "the video stream");
    m.stream->time_base = m.codec->time_base;
    m.stream->avg_frame_rate = m.codec->framerate, m.stream->r_frame_rate = m.codec->framerate;
    m.check(avio_open(&m.format->pb, file.c_str(), AVIO_FLAG_WRITE), "cannot write");
    m.check(avformat_write_header(m.format, nullptr), "the video header");
    m.frame->format = m.codec->pix_fmt, m.frame->width = width, m.frame->height = height;
    m.check(av_frame_get_buffer(m.frame, 0), "the frame buffer");
    m.scale = sws_getContext(width, height, AV_PIX_FMT_RGBA, width, height, m.codec->pix_fmt, SWS_BICUBIC,
                             nullptr, nullptr, nullptr);
    if (!m.scale) fail(name, "cannot convert frames to YUV");
}

H264Writer::~H264Writer() = default;

void H264Writer::write(const unsigned char* rgba) {
    Impl& m = *mImpl;
    m.check(av_frame_make_writable(m.frame), "the frame buffer");
    const std::uint8_t* src[1] = {rgba};
    const int stride[1] = {4 * m.width};
    sws_scale(m.scale, src, stride, 0, m.height, m.frame->data, m.frame->linesize);
    m.frame->pts = m.next++;
    m.encode(m.frame);
}

void H264Writer::finish() {
    Impl& m = *mImpl;
    if (m.finished) return;
    m.finished = true;
    m.encode(nullptr);
    m.check(av_write_trailer(m.format), "finishing the video");
    m.check(avio_closep(&m.format->pb), "closing the video");
}

}  // namespace arlight::capture
