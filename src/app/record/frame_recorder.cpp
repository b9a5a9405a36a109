#include "app/record/frame_recorder.hpp"

#include "sim/io/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO
#include <stb/stb_image_write.h>

namespace sph::app {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kQueueFrames = 4;

struct FileSink {
    std::FILE* f;
    bool ok = true;
};

void writeToFile(void* context, void* data, int size) {
    auto* sink = static_cast<FileSink*>(context);
    if (sink->ok && std::fwrite(data, 1, static_cast<std::size_t>(size), sink->f) != static_cast<std::size_t>(size)) {
        sink->ok = false;
    }
}

std::string shellQuote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

}  // namespace

std::string frameFileName(int index) {
    char b[32];
    std::snprintf(b, sizeof b, "frame_%05d.png", index);
    return b;
}

std::string writePng(const fs::path& file, int width, int height, const std::vector<std::uint8_t>& rgb) {
    // Level 5: within 5 % of the default's size at about half its time (1280x720, measured).
    stbi_write_png_compression_level = 5;
    return writeFileAtomically(file, [&](std::FILE* f) {
        FileSink sink{f};
        const int encoded = stbi_write_png_to_func(writeToFile, &sink, width, height, 3, rgb.data(), 3 * width);
        if (!encoded) errno = EINVAL;  // the encoder failed, not the disk
        return encoded && sink.ok;
    });
}

bool programOnPath(const std::string& name) {
    const char* path = std::getenv("PATH");
    std::stringstream dirs(path ? path : "/usr/bin:/bin");
    std::string dir;
    while (std::getline(dirs, dir, ':')) {
        if (!dir.empty() && access((fs::path(dir) / name).c_str(), X_OK) == 0) return true;
    }
    return false;
}

bool ffmpegAvailable() { return programOnPath("ffmpeg"); }

std::string ffmpegMissingMessage() {
    return "MP4 recording needs ffmpeg, which is not installed: `apt-get install ffmpeg` (Debian), "
           "or record PNG frames instead (V in the window, --render points headless) and join them later";
}

std::unique_ptr<FrameRecorder> FrameRecorder::pngSequence(const fs::path& dir, int firstIndex, std::string& error) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) {
        error = "cannot create the folder " + dir.string() + ": " + (ec ? ec.message() : "a file of that name exists");
        return nullptr;
    }
    if (access(dir.c_str(), W_OK) != 0) {
        error = "cannot write into " + dir.string() + ": " + std::strerror(errno);
        return nullptr;
    }
    auto r = std::unique_ptr<FrameRecorder>(new FrameRecorder());
    r->target_ = dir;
    r->nextIndex_ = firstIndex;
    r->start();
    return r;
}

std::unique_ptr<FrameRecorder> FrameRecorder::video(const fs::path& file, int width, int height, double fps,
                                                    std::string& error) {
    if (!ffmpegAvailable()) {
        error = ffmpegMissingMessage();
        return nullptr;
    }
    const fs::path parent = file.parent_path().empty() ? fs::path(".") : file.parent_path();
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec || !fs::is_directory(parent) || access(parent.c_str(), W_OK) != 0) {
        error = "cannot write " + file.string() + ": the folder " + parent.string() + " is not writable";
        return nullptr;
    }
    auto r = std::unique_ptr<FrameRecorder>(new FrameRecorder());
    r->target_ = file;
    r->partial_ = fs::path(file).concat(".part");
    r->isVideo_ = true;
    r->width_ = width;
    r->height_ = height;
    char size[64], rate[32];
    std::snprintf(size, sizeof size, "%dx%d", width, height);
    std::snprintf(rate, sizeof rate, "%.6g", fps);
    // yuv420p needs even sizes: pad by a pixel rather than fail on an odd window.
    const std::string cmd = "ffmpeg -hide_banner -loglevel error -nostdin -y -f rawvideo -pixel_format rgb24 -video_size " +
                            std::string(size) + " -framerate " + rate +
                            " -i - -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -preset veryfast -crf 20"
                            " -pix_fmt yuv420p -movflags +faststart -f mp4 " +
                            shellQuote(r->partial_.string());
    r->pipe_ = popen(cmd.c_str(), "w");
    if (!r->pipe_) {
        error = std::string("cannot start ffmpeg: ") + std::strerror(errno);
        return nullptr;
    }
    r->start();
    return r;
}

FrameRecorder::~FrameRecorder() { finish(); }

void FrameRecorder::start() { worker_ = std::thread([this] { run(); }); }

bool FrameRecorder::hasRoom() const {
    std::lock_guard lock(mutex_);
    return error_.empty() && !closing_ && queue_.size() < kQueueFrames;
}

void FrameRecorder::push(std::vector<std::uint8_t> rgb, int width, int height) {
    std::unique_lock lock(mutex_);
    if (!error_.empty() || closing_) return;
    cv_.wait(lock, [&] { return queue_.size() < kQueueFrames || !error_.empty(); });  // back-pressure, never a drop
    if (!error_.empty()) return;
    queue_.push_back(Frame{std::move(rgb), width, height});
    cv_.notify_all();
}

void FrameRecorder::run() {
    for (;;) {
        Frame f;
        {
            std::unique_lock lock(mutex_);
            cv_.wait(lock, [&] { return !queue_.empty() || closing_; });
            if (queue_.empty()) return;
            f = std::move(queue_.front());
            queue_.pop_front();
            cv_.notify_all();
        }
        const std::string err = writeFrame(f);
        std::lock_guard lock(mutex_);
        if (!err.empty()) {
            error_ = err;
            queue_.clear();
            cv_.notify_all();
            return;
        }
        ++written_;
    }
}

std::string FrameRecorder::writeFrame(const Frame& f) {
    if (!isVideo_) return writePng(target_ / frameFileName(nextIndex_++), f.width, f.height, f.rgb);
    if (f.width != width_ || f.height != height_) {
        return "the frame size changed from " + std::to_string(width_) + "x" + std::to_string(height_) + " to " +
               std::to_string(f.width) + "x" + std::to_string(f.height) + " during the video";
    }
    if (std::fwrite(f.rgb.data(), 1, f.rgb.size(), pipe_) != f.rgb.size()) {
        return "ffmpeg stopped taking frames for " + target_.string() + " (" + std::strerror(errno) +
               "): its own message is above (a full disk reads \"No space left on device\"); no video was kept";
    }
    return "";
}

std::string FrameRecorder::finish() {
    {
        std::lock_guard lock(mutex_);
        if (finished_) return error_;
        closing_ = true;
        cv_.notify_all();
    }
    if (worker_.joinable()) worker_.join();
    std::lock_guard lock(mutex_);
    finished_ = true;
    if (pipe_) {
        const int status = pclose(pipe_);
        pipe_ = nullptr;
        std::error_code ec;
        if (error_.empty() && (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)) {
            error_ = "ffmpeg failed to write " + target_.string() + " (exit status " +
                     std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")";
        }
        if (error_.empty()) {
            fs::rename(partial_, target_, ec);
            if (ec) error_ = "cannot write " + target_.string() + ": " + ec.message();
        }
        if (!error_.empty()) fs::remove(partial_, ec);
    }
    return error_;
}

bool FrameRecorder::failed() const {
    std::lock_guard lock(mutex_);
    return !error_.empty();
}

std::string FrameRecorder::error() const {
    std::lock_guard lock(mutex_);
    return error_;
}

int FrameRecorder::framesWritten() const {
    std::lock_guard lock(mutex_);
    return written_;
}

}  // namespace sph::app
