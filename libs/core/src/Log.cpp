#include "arlight/core/Log.h"

#include <cstdio>
#include <mutex>

namespace arlight::log {
namespace {

std::mutex gMutex;
Level gLevel = Level::Info;
std::function<void(Level, std::string_view)> gSink;

void emit(Level level, std::string_view message) {
    std::lock_guard lock(gMutex);
    if (level < gLevel) return;
    if (gSink) {
        gSink(level, message);
        return;
    }
    const char* prefix = level == Level::Warning ? "warning: " : level == Level::Error ? "error: " : "";
    std::fprintf(stderr, "arlight: %s%.*s\n", prefix, static_cast<int>(message.size()), message.data());
}

}  // namespace

void setLevel(Level level) {
    std::lock_guard lock(gMutex);
    gLevel = level;
}

std::function<void(Level, std::string_view)> setSink(std::function<void(Level, std::string_view)> sink) {
    std::lock_guard lock(gMutex);
    auto previous = std::move(gSink);
    gSink = std::move(sink);
    return previous;
}

void debug(std::string_view message) {
    emit(Level::Debug, message);
}
void info(std::string_view message) {
    emit(Level::Info, message);
}
void warn(std::string_view message) {
    emit(Level::Warning, message);
}
void error(std::string_view message) {
    emit(Level::Error, message);
}

}  // namespace arlight::log
