#pragma once
/// \file
/// Internal to services/security: owning pointers for OpenSSL objects, memory BIOs and the
/// OpenSSL error queue as text. Not part of the public API (the public headers speak PEM strings).

#include <openssl/bio.h>
#include <openssl/evp.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>

#include <memory>
#include <string>

namespace vigil::security::ossl {

template <typename T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

/// The OpenSSL error queue as one line (and clears it); "no detail" when it is empty.
std::string Errors();

/// A read-only memory BIO over `text` (which must outlive it).
Bio MemIn(const std::string& text);
/// An empty writable memory BIO, and its contents.
Bio MemOut();
std::string Contents(BIO* b);

/// PEM parsing; nullptr when `pem` holds no certificate / private key.
Cert ReadCert(const std::string& pem);
Key ReadKey(const std::string& pem);
std::string CertPem(X509* cert);
std::string KeyPem(EVP_PKEY* key);

/// A store trusting the one certificate in `ca_pem`; nullptr when it does not parse.
Store TrustOnly(const std::string& ca_pem);

}  // namespace vigil::security::ossl
