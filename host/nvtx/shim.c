/*
 * The host's NVTX calls, in the tool's own domain. NVTX v3 is header-only: these wrappers
 * instantiate it once. Without an NVIDIA tool (or another NVTX injection library named by
 * NVTX_INJECTION64_PATH) every call returns after one predictable branch.
 */
#include "nvtx3/nvToolsExt.h"

void *vgpu_nvtx_domain_create(const char *name)
{
    return (void *)nvtxDomainCreateA(name);
}

static void attributes(nvtxEventAttributes_t *a, const char *message)
{
    *a = (nvtxEventAttributes_t){0};
    a->version = NVTX_VERSION;
    a->size = NVTX_EVENT_ATTRIB_STRUCT_SIZE;
    a->messageType = NVTX_MESSAGE_TYPE_ASCII;
    a->message.ascii = message;
}

int vgpu_nvtx_range_push(void *domain, const char *message)
{
    nvtxEventAttributes_t a;
    attributes(&a, message);
    return nvtxDomainRangePushEx((nvtxDomainHandle_t)domain, &a);
}

int vgpu_nvtx_range_pop(void *domain)
{
    return nvtxDomainRangePop((nvtxDomainHandle_t)domain);
}

void vgpu_nvtx_mark(void *domain, const char *message)
{
    nvtxEventAttributes_t a;
    attributes(&a, message);
    nvtxDomainMarkEx((nvtxDomainHandle_t)domain, &a);
}
