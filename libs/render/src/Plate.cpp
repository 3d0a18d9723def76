#include "Plate.h"

#include "arlight/core/Error.h"
#include "arlight/gpu/Context.h"

namespace arlight::render {

void Plate::set(const ImageRGBA& plate) {
    if (plate.width() < 1 || plate.height() < 1) throw Error("Renderer: the background plate is empty");
    if (!mTexture.id() || mWidth != plate.width() || mHeight != plate.height()) {
        mTexture = gpu::createTexture(GL_TEXTURE_2D);
        glTextureStorage2D(mTexture.id(), 1, GL_RGBA32F, plate.width(), plate.height());
    }
    glTextureSubImage2D(mTexture.id(), 0, 0, 0, plate.width(), plate.height(), GL_RGBA, GL_FLOAT,
                        plate.data());
    mWidth = plate.width();
    mHeight = plate.height();
    gpu::checkGlError("Renderer::setPlate");
}

void Plate::clear() {
    mTexture.reset();
    mWidth = mHeight = 0;
}

}  // namespace arlight::render
