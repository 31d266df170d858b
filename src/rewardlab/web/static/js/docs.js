// /docs: Swagger UI, served from the installed swagger-ui-bundle package so it works with no
// internet. Started from this file rather than an inline script, so that a
// Content-Security-Policy can forbid inline code.

const root = document.querySelector("#swagger-ui");
window.SwaggerUIBundle({
  url: root.dataset.openapi,
  domNode: root,
  presets: [window.SwaggerUIBundle.presets.apis],
  layout: "BaseLayout",
  deepLinking: true,
  // The default validator is an online service: the badge would be a request off this machine.
  validatorUrl: null,
});
