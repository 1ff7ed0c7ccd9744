#pragma once
#include <cuda_runtime_api.h>

#include <cstddef>
#include <utility>
#include <vector>

#include "cuda/cuda_check.hpp"

namespace hopper::cuda {

/// Owns `size` elements of device memory (plain cudaMalloc; freed on destruction).
template <class T>
class DeviceBuffer {
public:
    DeviceBuffer() = default;
    explicit DeviceBuffer(std::size_t n) { resize(n); }
    ~DeviceBuffer() { release(); }
    DeviceBuffer(const DeviceBuffer&) = delete;
    DeviceBuffer& operator=(const DeviceBuffer&) = delete;
    DeviceBuffer(DeviceBuffer&& o) noexcept { swap(o); }
    DeviceBuffer& operator=(DeviceBuffer&& o) noexcept {
        swap(o);
        return *this;
    }

    /// Reallocates (contents are lost) when the size changes.
    void resize(std::size_t n) {
        if (n == m_size) return;
        release();
        if (n > 0) HOPPER_CUDA_CHECK(cudaMalloc(reinterpret_cast<void**>(&m_data), n * sizeof(T)));
        m_size = n;
    }
    T* data() { return m_data; }
    const T* data() const { return m_data; }
    std::size_t size() const { return m_size; }
    std::size_t bytes() const { return m_size * sizeof(T); }

    /// Copies `n` elements from the host into [offset, offset + n) on `stream`.
    void upload(const T* host, std::size_t n, std::size_t offset, cudaStream_t stream) {
        if (n == 0) return;
        HOPPER_CUDA_CHECK(cudaMemcpyAsync(m_data + offset, host, n * sizeof(T),
                                          cudaMemcpyHostToDevice, stream));
    }
    void download(T* host, std::size_t n, std::size_t offset, cudaStream_t stream) const {
        if (n == 0) return;
        HOPPER_CUDA_CHECK(cudaMemcpyAsync(host, m_data + offset, n * sizeof(T),
                                          cudaMemcpyDeviceToHost, stream));
    }
    void fill_zero(std::size_t n, std::size_t offset, cudaStream_t stream) {
        if (n == 0) return;
        HOPPER_CUDA_CHECK(cudaMemsetAsync(m_data + offset, 0, n * sizeof(T), stream));
    }

private:
    void release() {
        if (m_data) cudaFree(m_data);  // never throws from a destructor
        m_data = nullptr;
        m_size = 0;
    }
    void swap(DeviceBuffer& o) noexcept {
        std::swap(m_data, o.m_data);
        std::swap(m_size, o.m_size);
    }
    T* m_data = nullptr;
    std::size_t m_size = 0;
};

/// Page-locked host memory for staging device data (cudaMallocHost), `size` elements.
template <class T>
class PinnedBuffer {
public:
    PinnedBuffer() = default;
    ~PinnedBuffer() {
        if (m_data) cudaFreeHost(m_data);
    }
    PinnedBuffer(const PinnedBuffer&) = delete;
    PinnedBuffer& operator=(const PinnedBuffer&) = delete;

    /// At least n elements (contents are lost when it grows).
    void reserve(std::size_t n) {
        if (n <= m_size) return;
        if (m_data) cudaFreeHost(m_data);
        m_data = nullptr;
        HOPPER_CUDA_CHECK(cudaMallocHost(reinterpret_cast<void**>(&m_data), n * sizeof(T)));
        m_size = n;
    }
    T* data() { return m_data; }

private:
    T* m_data = nullptr;
    std::size_t m_size = 0;
};

}  // namespace hopper::cuda
