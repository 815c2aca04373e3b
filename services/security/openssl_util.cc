#include "services/security/openssl_util.h"

#include <openssl/err.h>
#include <openssl/pem.h>

namespace vigil::security::ossl {

std::string Errors() {
  std::string out;
  const char* data = nullptr;
  int flags = 0;
  while (const unsigned long e = ERR_get_error_all(nullptr, nullptr, nullptr, &data, &flags)) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    out += (out.empty() ? "" : "; ") + std::string(buf);
    if (data != nullptr && (flags & ERR_TXT_STRING) && *data) out += " (" + std::string(data) + ")";
  }
  return out.empty() ? "no detail" : out;
}

Bio MemIn(const std::string& text) {
  return Bio(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
}

Bio MemOut() { return Bio(BIO_new(BIO_s_mem())); }

std::string Contents(BIO* b) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(b, &data);
  return n > 0 ? std::string(data, static_cast<std::size_t>(n)) : std::string();
}

Cert ReadCert(const std::string& pem) {
  auto b = MemIn(pem);
  return Cert(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
}

Key ReadKey(const std::string& pem) {
  auto b = MemIn(pem);
  return Key(PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr));
}

std::string CertPem(X509* cert) {
  auto b = MemOut();
  PEM_write_bio_X509(b.get(), cert);
  return Contents(b.get());
}

std::string KeyPem(EVP_PKEY* key) {
  auto b = MemOut();
  PEM_write_bio_PrivateKey(b.get(), key, nullptr, nullptr, 0, nullptr, nullptr);
  return Contents(b.get());
}

Store TrustOnly(const std::string& ca_pem) {
  auto ca = ReadCert(ca_pem);
  if (!ca) return nullptr;
  Store store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), ca.get()) != 1) return nullptr;
  return store;
}

}  // namespace vigil::security::ossl
