// Talking to the lab's server: JSON in, JSON out, and one error type that names the field.

export class ApiError extends Error {
  constructor(status, field, message) {
    super(message);
    this.status = status;
    this.field = field;
  }
}

export async function api(path, body) {
  const options = body === undefined
    ? {}
    : { method: "POST", headers: { "content-type": "application/json" }, body: JSON.stringify(body) };
  let response;
  try {
    response = await fetch(path, options);
  } catch {
    throw new ApiError(0, null, "The lab's server is not answering. Is `rewardlab lab` still running?");
  }
  const payload = await response.json().catch(() => ({}));
  if (!response.ok) {
    const message = payload.message || (typeof payload.detail === "string" ? payload.detail : response.statusText);
    throw new ApiError(response.status, payload.field ?? null, message);
  }
  return payload;
}
