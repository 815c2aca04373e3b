#include "services/security/security_check.h"

#include <openssl/x509_vfy.h>

#include <fstream>
#include <sstream>
#include <vector>

#include "services/security/openssl_util.h"
#include "services/security/pki.h"
#include "services/security/security_documents.h"

namespace vigil::security {
namespace {

std::optional<std::string> Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return s.str();
}

/// "valid from A to B (UTC), now C" when `now` is outside [not_before, not_after], else "".
std::string TimeProblem(std::time_t not_before, std::time_t not_after, std::time_t now) {
  const std::string span =
      FormatUtc(not_before) + " to " + FormatUtc(not_after) + " UTC, now " + FormatUtc(now);
  if (now > not_after) return "expired: valid from " + span;
  if (now < not_before) return "not yet valid: valid from " + span;
  return "";
}

/// The text of the first <tag>...</tag> in `xml` (entities decoded), or nullopt.
std::optional<std::string> Element(const std::string& xml, const std::string& tag,
                                   std::size_t from = 0) {
  const auto open = xml.find("<" + tag + ">", from);
  if (open == std::string::npos) return std::nullopt;
  const auto start = open + tag.size() + 2;
  const auto close = xml.find("</" + tag + ">", start);
  if (close == std::string::npos) return std::nullopt;
  std::string raw = xml.substr(start, close - start), out;
  static const std::vector<std::pair<std::string, char>> kEntities = {
      {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
  for (std::size_t i = 0; i < raw.size();) {
    bool replaced = false;
    for (const auto& [entity, c] : kEntities) {
      if (raw.compare(i, entity.size(), entity) == 0) {
        out += c, i += entity.size(), replaced = true;
        break;
      }
    }
    if (!replaced) out += raw[i++];
  }
  return out;
}

struct Grant {
  std::string subject;
  std::time_t not_before = 0, not_after = 0;
  /// The same times as Fast DDS 2.9.1 reads them: std::get_time then std::mktime, i.e. as the
  /// local time of this process (standard time), whatever the zone they were written in.
  std::time_t local_not_before = 0, local_not_after = 0;
  bool times_ok = false;
};

/// `text` (UTC as written) read as local standard time, as Fast DDS's PermissionsParser does.
std::time_t AsLocalTime(const std::string& text) {
  std::tm tm{};
  strptime(text.c_str(), "%Y-%m-%dT%H:%M:%S", &tm);
  tm.tm_isdst = 0;
  return std::mktime(&tm);
}

std::vector<Grant> GrantsOf(const std::string& xml) {
  std::vector<Grant> grants;
  for (auto at = xml.find("<grant "); at != std::string::npos; at = xml.find("<grant ", at + 1)) {
    const auto end = xml.find("</grant>", at);
    const std::string g = xml.substr(at, end == std::string::npos ? std::string::npos : end - at);
    Grant grant;
    grant.subject = Element(g, "subject_name").value_or("");
    const auto nb = Element(g, "not_before"), na = Element(g, "not_after");
    grant.times_ok =
        nb && na && ParseUtc(*nb, &grant.not_before) && ParseUtc(*na, &grant.not_after);
    if (grant.times_ok) {
      grant.local_not_before = AsLocalTime(*nb);
      grant.local_not_after = AsLocalTime(*na);
    }
    grants.push_back(grant);
  }
  return grants;
}

/// The domain ids a document's <id> and <id_range> elements cover, as inclusive ranges.
std::vector<std::pair<long, long>> DomainsIn(const std::string& xml) {
  std::vector<std::pair<long, long>> out;
  auto number = [](const std::optional<std::string>& t, long fallback) {
    return t && !t->empty() && t->find_first_not_of("0123456789 ") == std::string::npos
               ? std::stol(*t)
               : fallback;
  };
  for (auto at = xml.find("<id_range>"); at != std::string::npos;
       at = xml.find("<id_range>", at + 1)) {
    const std::string r = xml.substr(at, xml.find("</id_range>", at) - at);
    out.emplace_back(number(Element(r, "min"), 0), number(Element(r, "max"), 232));
  }
  for (auto at = xml.find("<id>"); at != std::string::npos; at = xml.find("<id>", at + 1)) {
    const long id = number(Element(xml, "id", at), -1);
    if (id >= 0) out.emplace_back(id, id);
  }
  return out;
}

bool Covers(const std::vector<std::pair<long, long>>& ranges, int domain) {
  for (const auto& [lo, hi] : ranges)
    if (lo <= domain && domain <= hi) return true;
  return false;
}

std::string Describe(const std::vector<std::pair<long, long>>& ranges) {
  std::string out;
  for (const auto& [lo, hi] : ranges)
    out += (out.empty() ? "" : ", ") + std::to_string(lo) + "-" + std::to_string(hi);
  return out.empty() ? "none" : out;
}

}  // namespace

std::optional<Problem> CheckParticipant(const ParticipantFiles& f, const std::string& participant,
                                        std::time_t now, std::optional<int> domain) {
  const std::vector<std::pair<const char*, const std::string*>> all = {
      {"identity CA certificate", &f.identity_ca},
      {"identity certificate", &f.cert},
      {"private key", &f.key},
      {"permissions CA certificate", &f.permissions_ca},
      {"governance", &f.governance},
      {"permissions", &f.permissions}};
  std::vector<std::string> text;
  for (const auto& [what, path] : all) {
    auto t = Read(*path);
    if (!t) return Problem{*path, std::string("missing or unreadable: expected the ") + what};
    text.push_back(std::move(*t));
  }
  const std::string &ca_text = text[0], &cert_text = text[1], &key_text = text[2],
                    &pca_text = text[3], &gov_text = text[4], &perm_text = text[5];

  for (const auto& [path, pem] :
       {std::pair{&f.identity_ca, &ca_text}, {&f.permissions_ca, &pca_text}}) {
    if (!ossl::ReadCert(*pem))
      return Problem{*path, "expected a PEM CA certificate: " + ossl::Errors()};
    const auto info = ReadCertInfo(*pem);
    if (auto t = TimeProblem(info.not_before, info.not_after, now); !t.empty())
      return Problem{*path, "CA certificate " + t};
  }

  auto cert = ossl::ReadCert(cert_text);
  if (!cert) return Problem{f.cert, "expected a PEM certificate: " + ossl::Errors()};
  const auto info = ReadCertInfo(cert_text);
  if (auto t = TimeProblem(info.not_before, info.not_after, now); !t.empty())
    return Problem{f.cert, "certificate " + t};
  {
    auto store = ossl::TrustOnly(ca_text);
    ossl::StoreCtx ctx(X509_STORE_CTX_new());
    if (!store || !ctx || X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr) != 1)
      return Problem{f.identity_ca, "cannot set up certificate verification: " + ossl::Errors()};
    X509_STORE_CTX_set_flags(ctx.get(), X509_V_FLAG_NO_CHECK_TIME);  // time checked above
    if (X509_verify_cert(ctx.get()) != 1) {
      return Problem{
          f.cert, "not issued by the CA in " + f.identity_ca + " (issuer " + info.issuer_rfc2253 +
                      "; OpenSSL: " +
                      X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) + ")"};
    }
  }
  if (info.common_name != participant)
    return Problem{f.cert, "certificate is for '" + info.common_name + "' (subject " +
                               info.subject_rfc2253 + "): expected CN=" + participant};

  auto key = ossl::ReadKey(key_text);
  if (!key) return Problem{f.key, "expected a PEM private key: " + ossl::Errors()};
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    (void)ossl::Errors();
    return Problem{f.key, "private key does not belong to the certificate " + f.cert};
  }

  std::string why;
  const auto gov_xml = VerifySmime(gov_text, pca_text, &why);
  if (!gov_xml)
    return Problem{f.governance,
                   "governance " + why + " (expected signed by " + f.permissions_ca + ")"};
  const auto perm_xml = VerifySmime(perm_text, pca_text, &why);
  if (!perm_xml)
    return Problem{f.permissions,
                   "permissions " + why + " (expected signed by " + f.permissions_ca + ")"};
  if (domain) {
    for (const auto& [path, xml] :
         {std::pair{&f.governance, &*gov_xml}, {&f.permissions, &*perm_xml}}) {
      const auto covered = DomainsIn(*xml);
      if (!Covers(covered, *domain))
        return Problem{*path, "covers domains " + Describe(covered) + ": expected domain " +
                                  std::to_string(*domain) +
                                  " (Fast DDS would refuse every reader and writer)"};
    }
  }
  const auto grants = GrantsOf(*perm_xml);
  const Grant* mine = nullptr;
  for (const auto& g : grants)
    if (SameSubject(g.subject, info.subject_rfc2253)) mine = &g;
  if (!mine) {
    std::string named;
    for (const auto& g : grants) named += (named.empty() ? "" : ", ") + g.subject;
    return Problem{f.permissions, "no grant for the certificate's subject: expected " +
                                      info.subject_rfc2253 + ", got " +
                                      (named.empty() ? "no grant" : named)};
  }
  if (!mine->times_ok)
    return Problem{f.permissions,
                   "grant validity: expected not_before and not_after of the form "
                   "2026-01-31T12:00:00"};
  if (auto t = TimeProblem(mine->not_before, mine->not_after, now); !t.empty())
    return Problem{f.permissions, "permissions " + t};
  if (auto t = TimeProblem(mine->local_not_before, mine->local_not_after, now); !t.empty()) {
    return Problem{f.permissions,
                   "permissions " + t +
                       " as Fast DDS will read them: it takes their UTC times for local time, "
                       "and this process's time zone (TZ) is not UTC: expected TZ=UTC"};
  }
  return std::nullopt;
}

}  // namespace vigil::security
