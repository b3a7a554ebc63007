// Helpers of the Firefox smoke suite (firefox.test.mjs): serve the site on a free loopback port
// and drive Debian's firefox-esr over WebDriver BiDi with puppeteer-core (no browser download),
// headless, in a fresh profile whose preferences keep Firefox off the network.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import puppeteer from 'puppeteer-core';
import { serve } from '../../scripts/serve.mjs';
import { www } from './lib.mjs';

export const FIREFOX = process.env.FIREFOX || '/usr/bin/firefox-esr';

// Bounded waits, generous for a loaded 2-core machine: a study, a launch, one protocol call.
export const WAIT_MS = 90000;
const LAUNCH_MS = 60000;

// puppeteer-core already turns off updates, safe browsing, data reporting and the start pages;
// these close the other doors through which Firefox calls home at start or while idle. Any
// request that still goes to another host is sent to a closed loopback port (the proxy), never
// resolved or sent out; the served site is on loopback, which Firefox never proxies.
export const PREFS = {
  'network.proxy.type': 1,
  'network.proxy.http': '127.0.0.1',
  'network.proxy.http_port': 9,
  'network.proxy.ssl': '127.0.0.1',
  'network.proxy.ssl_port': 9,
  'network.proxy.share_proxy_settings': true,
  'network.proxy.allow_hijacking_localhost': false,
  'network.captive-portal-service.enabled': false,
  'network.connectivity-service.enabled': false,
  'network.dns.disablePrefetch': true,
  'network.prefetch-next': false,
  'network.predictor.enabled': false,
  'network.trr.mode': 5,
  'app.update.auto': false,
  'app.update.enabled': false,
  'app.normandy.enabled': false,
  'app.shield.optoutstudies.enabled': false,
  'toolkit.telemetry.enabled': false,
  'toolkit.telemetry.unified': false,
  'toolkit.telemetry.archive.enabled': false,
  'toolkit.telemetry.server': '',
  'toolkit.coverage.opt-out': true,
  'datareporting.usage.uploadEnabled': false,
  'browser.ping-centre.telemetry': false,
  'browser.newtabpage.activity-stream.feeds.telemetry': false,
  'browser.newtabpage.activity-stream.telemetry': false,
  'browser.discovery.enabled': false,
  'browser.region.update.enabled': false,
  'browser.region.network.url': '',
  'browser.topsites.contile.enabled': false,
  'browser.safebrowsing.provider.mozilla.updateURL': '',
  'browser.safebrowsing.provider.google4.updateURL': '',
  'browser.safebrowsing.provider.google.updateURL': '',
  'extensions.blocklist.enabled': false,
  'extensions.systemAddon.update.enabled': false,
  'extensions.getAddons.showPane': false,
  'geo.provider.network.url': '',
  'media.gmp-gmpopenh264.enabled': false,
  'media.gmp-widevinecdm.enabled': false,
  'messaging-system.rsexperimentloader.enabled': false,
  'dom.push.enabled': false,
  'dom.push.connection.enabled': false,
  'identity.fxaccounts.enabled': false,
  'security.OCSP.enabled': 0,
  'security.remote_settings.crlite_filters.enabled': false,
  'security.remote_settings.intermediates.enabled': false,
  'privacy.query_stripping.enabled': false,
  // Remote Settings (blocklists, certificate lists, search config) polls its server at start; a
  // release build honours another server only with MOZ_REMOTE_SETTINGS_DEVTOOLS=1 (set at launch)
  'services.settings.server': 'http://127.0.0.1:9/v1',
  'network.dns.native_https_query': false,
  'network.dns.echconfig.enabled': false,
};

/** Serves the site and starts firefox-esr in a new profile; close() ends both, even after a failure. */
export async function start({ width = 1400, height = 1000 } = {}) {
  if (!fs.existsSync(path.join(www, 'pkg', 'wheelrail_bg.wasm'))) {
    throw new Error(`${www}/pkg is missing: run \`make dist\` (or \`make web-build\`) first`);
  }
  if (!fs.existsSync(FIREFOX)) {
    throw new Error(`${FIREFOX} is missing: run \`make web-tools\` (installs Debian's firefox-esr) or set FIREFOX`);
  }
  const server = await serve({ root: www, port: 0 });
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'wheelrail-firefox-'));
  let browser = null;
  const close = async () => {
    if (browser) {
      const proc = browser.process();
      await Promise.race([browser.close(), new Promise((r) => setTimeout(r, 15000))]).catch(() => {});
      if (proc && proc.exitCode === null && proc.signalCode === null) proc.kill('SIGKILL');
    }
    await server.close();
    fs.rmSync(profile, { recursive: true, force: true });
  };
  try {
    browser = await puppeteer.launch({
      browser: 'firefox',
      executablePath: FIREFOX,
      headless: true,
      userDataDir: profile,
      extraPrefsFirefox: PREFS,
      defaultViewport: { width, height },
      timeout: LAUNCH_MS,
      protocolTimeout: WAIT_MS,
      env: { ...process.env, MOZ_CRASHREPORTER_DISABLE: '1', MOZ_DISABLE_AUTO_SAFE_MODE: '1', MOZ_REMOTE_SETTINGS_DEVTOOLS: '1' },
    });
  } catch (err) {
    await close();
    throw new Error(`firefox-esr did not start (${FIREFOX}): ${err.message}`);
  }
  return { server, browser, url: server.url, close };
}

/** A new page that records console errors, page errors and any request that leaves the site. */
export async function openPage(env, url) {
  const page = await env.browser.newPage();
  page.setDefaultTimeout(WAIT_MS);
  const errors = [];
  const offsite = [];
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(`console: ${m.text()}`);
  });
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message || e}`));
  page.on('request', (r) => {
    const u = r.url();
    if (!u.startsWith(env.url) && !/^(data|blob|about):/.test(u)) offsite.push(u);
  });
  page.errors = errors;
  page.offsite = offsite;
  if (url) await page.goto(url);
  return page;
}

/** Waits until `fn` (run in the page) is truthy, naming `what` if it is not within the wait.
 *  (puppeteer awaits a promise that `fn` returns: test a promise's presence with `!!`.) */
export async function waitFor(target, what, fn, arg, timeout = WAIT_MS) {
  try {
    await target.waitForFunction(fn, { timeout, polling: 100 }, arg);
  } catch (err) {
    const status = await target.evaluate(() => document.getElementById('status')?.textContent ?? '').catch(() => '?');
    throw new Error(`Firefox: waited ${timeout / 1000} s for ${what}; the status line says "${status}" (${err.message})`);
  }
}

/** The page's API is up and its load's own study has drawn (firstRun settled). */
export async function loaded(target) {
  await waitFor(target, 'window.wheelrail', () => !!(window.wheelrail && window.wheelrail.ready));
  await target.evaluate(() => window.wheelrail.ready);
  await waitFor(target, 'the first run', () => !!window.wheelrail.firstRun);
  return target.evaluate(() => window.wheelrail.firstRun);
}
