"""/docs works in a classroom with no internet: Swagger UI comes from an installed package."""

from __future__ import annotations

import ipaddress
import re
from urllib.parse import urlsplit

import pytest
from fastapi.testclient import TestClient
from playwright.sync_api import Page, Route, expect


def _on_this_machine(url: str) -> bool:
    host = urlsplit(url).hostname or ""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def test_the_docs_page_loads_nothing_from_elsewhere_and_runs_no_inline_code(
    client: TestClient,
) -> None:
    html = client.get("/docs").text
    assert re.findall(r"<script(?![^>]*\bsrc=)|<style|\sstyle=|\son\w+=", html) == []
    links = re.findall(r'(?:src|href)="([^"]+)"', html)
    assert links and all(link.startswith("/") and not link.startswith("//") for link in links)
    for link in links:
        assert client.get(link).status_code == 200, link
    assert client.get("/redoc").status_code == 404  # ReDoc would need a CDN


@pytest.mark.browser
def test_the_docs_list_every_operation_with_the_internet_blocked(page: Page, base_url: str) -> None:
    blocked: list[str] = []

    def this_machine_only(route: Route) -> None:
        if _on_this_machine(route.request.url):
            route.continue_()
        else:
            blocked.append(route.request.url)
            route.abort()

    page.route("**/*", this_machine_only)
    schema = page.request.get(base_url + "/openapi.json").json()
    operations = sorted(
        (method.upper(), path) for path, item in schema["paths"].items() for method in item
    )
    page.goto(base_url + "/docs")
    blocks = page.locator(".opblock")
    expect(blocks).to_have_count(len(operations))
    shown = blocks.evaluate_all(
        """blocks => blocks.map((block) => [
            block.querySelector('.opblock-summary-method').textContent,
            block.querySelector('.opblock-summary-path').dataset.path,
        ])"""
    )
    assert sorted(tuple(pair) for pair in shown) == operations
    assert blocked == []
